// Stage 1, the scene: reading OBJ meshes (and their MTL materials) from disk.
//
// One parser reads the file, and the mesh is built only from what it returned: every index is
// checked against the vertices and normals that this same parser counted, so no second
// reading of the file (with its own idea of where lines and words end) can disagree with it.
// Lines end at LF, CR LF or a lone CR; words are separated by spaces, tabs, vertical tabs and
// form feeds. Faces may have any number of corners (fans from the first corner).
#include "scene/obj_loader.h"

#include "input_file.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string_view>

namespace phongcl {

namespace {

bool is_word_separator(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

// The words of one line, a `#` and what follows it left out.
std::vector<std::string_view> split_words(std::string_view line) {
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_word_separator(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !is_word_separator(line[i])) ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

// Calls `each(number, line)` for every line of `text`: LF, CR LF and a lone CR each end one.
template <typename Each>
void for_each_line(std::string_view text, Each&& each) {
    std::size_t number = 1;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = start;
        while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
        each(number++, text.substr(start, end - start));
        if (end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n') ++end;
        start = end + 1;
    }
}

// A mesh or material file must be text: refuses a UTF-16 file and bytes no text file holds,
// naming what was found. Returns the text without a UTF-8 byte order mark.
std::string_view checked_text(const std::string& text, const std::filesystem::path& file, const char* kind) {
    const auto refuse = [&](const std::string& where, const std::string& found) {
        throw InputError(file.string(), where, std::string("not a text ") + kind + " file: found " + found);
    };
    if (text.size() >= 2 && ((text[0] == '\xff' && text[1] == '\xfe') || (text[0] == '\xfe' && text[1] == '\xff')))
        refuse("", "a UTF-16 byte order mark (save the file as UTF-8 or ASCII)");
    std::size_t line = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n' || (c == '\r' && !(i + 1 < text.size() && text[i + 1] == '\n'))) ++line;
        if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\v' && c != '\f') || c == 0x7f) {
            char byte[8];
            std::snprintf(byte, sizeof byte, "0x%02x", c);
            refuse("line " + std::to_string(line), std::string("the control byte ") + byte +
                                                        (c == 0 ? " (NUL: a binary or UTF-16 file?)" : ""));
        }
    }
    std::string_view view(text);
    if (view.substr(0, 3) == "\xef\xbb\xbf") view.remove_prefix(3);
    return view;
}

// A finite number that fits a float, or false. A leading '+' is allowed.
bool parse_float(std::string_view word, float& value) {
    if (!word.empty() && word[0] == '+') word.remove_prefix(1);
    double number = 0.0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), number);
    if (error != std::errc() || end != word.data() + word.size()) return false;
    if (!std::isfinite(number) || std::abs(number) > double(std::numeric_limits<float>::max())) return false;
    value = static_cast<float>(number);
    return true;
}

std::string quoted(std::string_view word) { return "\"" + std::string(word) + "\""; }

// What one pass over an OBJ file returns: the vertex data and faces exactly as the file gives
// them, every index already resolved (0-based) and checked against these very arrays.
struct ObjContents {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::size_t texcoords = 0;
    // Corners of all faces in order; a corner's normal is -1 when it names none.
    std::vector<std::uint32_t> corner_position;
    std::vector<std::int64_t> corner_normal;
    std::vector<std::size_t> face_first;  // face f's corners: [face_first[f], face_first[f + 1])
    std::vector<int> face_usemtl;         // index into usemtl_names, -1 before any usemtl
    std::vector<std::string> usemtl_names;
    std::vector<std::size_t> usemtl_lines;  // the first line naming each
    std::vector<std::pair<std::filesystem::path, std::size_t>> libraries;  // with their lines
};

class ObjParser {
public:
    explicit ObjParser(const std::filesystem::path& file) : file_(file) {}

    ObjContents parse(std::string_view text) {
        for_each_line(text, [&](std::size_t number, std::string_view line) {
            line_ = number;
            read_line(split_words(line));
        });
        contents_.face_first.push_back(contents_.corner_position.size());
        return std::move(contents_);
    }

private:
    [[noreturn]] void fail(const std::string& reason) const {
        throw InputError(file_.string(), "line " + std::to_string(line_), reason);
    }

    void read_line(const std::vector<std::string_view>& words) {
        if (words.empty()) return;
        const std::string_view keyword = words[0];
        if (keyword == "v") {
            const auto n = numbers(words, 3, 7, "a vertex (v) needs x y z");
            contents_.positions.emplace_back(n[0], n[1], n[2]);
        } else if (keyword == "vn") {
            const auto n = numbers(words, 3, 3, "a normal (vn) needs x y z");
            contents_.normals.emplace_back(n[0], n[1], n[2]);
        } else if (keyword == "vt") {
            numbers(words, 1, 3, "a texture coordinate (vt) needs u [v [w]]");
            ++contents_.texcoords;
        } else if (keyword == "f") {
            read_face(words);
        } else if (keyword == "mtllib") {
            if (words.size() < 2) fail("mtllib names no file");
            for (std::size_t i = 1; i < words.size(); ++i) {
                const auto library = file_.parent_path() / std::string(words[i]);
                if (const std::string problem = not_a_regular_file(library); problem == "does not exist")
                    fail("material library not found: " + library.string());
                else if (problem.rfind("is ", 0) == 0)  // a directory, a FIFO, a device: input_file.h's words
                    fail("material library " + library.string() + " " + problem +
                         ", not a regular material library file");
                else if (!problem.empty())
                    fail("cannot open the material library file " + library.string() + ": " + problem);
                contents_.libraries.emplace_back(library, line_);
            }
        } else if (keyword == "usemtl") {
            if (words.size() < 2) fail("usemtl names no material");
            const std::string name(words[1]);
            auto [it, inserted] = usemtl_index_.try_emplace(name, int(contents_.usemtl_names.size()));
            if (inserted) {
                contents_.usemtl_names.push_back(name);
                contents_.usemtl_lines.push_back(line_);
            }
            current_usemtl_ = it->second;
        }
        // Other statements (o, g, s, l, p, ...) do not change the triangles.
    }

    std::array<float, 7> numbers(const std::vector<std::string_view>& words, std::size_t least, std::size_t most,
                                 const std::string& expected) const {
        const std::size_t count = words.size() - 1;
        if (count < least || count > most)
            fail(expected + ", got " + std::to_string(count) + " value" + (count == 1 ? "" : "s"));
        std::array<float, 7> values{};
        for (std::size_t i = 1; i < words.size(); ++i)
            if (!parse_float(words[i], values[i - 1]))
                fail(quoted(words[i]) + " is not a finite number that fits a float");
        return values;
    }

    // One index of a face corner: 1-based, or negative counting back from the last one read.
    std::size_t index(std::string_view text, std::size_t count, const char* what, const char* plural) const {
        long long value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || error == std::errc::invalid_argument || end != text.data() + text.size())
            fail(quoted(text) + " is not a " + std::string(what) + " index");
        const long long resolved = value > 0 ? value - 1 : static_cast<long long>(count) + value;
        if (error != std::errc() || value == 0 || resolved < 0 || resolved >= static_cast<long long>(count))
            fail(std::string(what) + " index " + std::string(text) + " is out of range: " + std::to_string(count) +
                 " " + (count == 1 ? what : plural) + " defined so far");
        return static_cast<std::size_t>(resolved);
    }

    void read_face(const std::vector<std::string_view>& words) {
        if (words.size() < 4) fail("a face (f) needs at least 3 corners, got " + std::to_string(words.size() - 1));
        contents_.face_first.push_back(contents_.corner_position.size());
        contents_.face_usemtl.push_back(current_usemtl_);
        for (std::size_t i = 1; i < words.size(); ++i) {
            // v, v/vt, v//vn or v/vt/vn
            const std::string_view corner = words[i];
            std::array<std::string_view, 3> parts;
            std::size_t part_count = 0;
            std::size_t start = 0;
            while (true) {
                const std::size_t slash = corner.find('/', start);
                if (part_count == 3) fail(quoted(corner) + " is not a face corner");
                parts[part_count++] = corner.substr(start, slash == std::string_view::npos ? slash : slash - start);
                if (slash == std::string_view::npos) break;
                start = slash + 1;
            }
            contents_.corner_position.push_back(static_cast<std::uint32_t>(
                index(parts[0], contents_.positions.size(), "vertex", "vertices")));
            if (part_count >= 2 && !(part_count == 3 && parts[1].empty()))
                index(parts[1], contents_.texcoords, "texture coordinate", "texture coordinates");
            contents_.corner_normal.push_back(
                part_count == 3 ? static_cast<std::int64_t>(index(parts[2], contents_.normals.size(), "normal", "normals"))
                                : -1);
        }
    }

    std::filesystem::path file_;
    std::size_t line_ = 0;
    ObjContents contents_;
    std::map<std::string, int> usemtl_index_;
    int current_usemtl_ = -1;
};

// An MTL library's materials, in the file's order; each color checked finite and ≥ 0.
void read_mtl(const std::filesystem::path& file, std::vector<Material>& materials, std::vector<std::string>& names) {
    const std::string bytes = read_input_file(file, "material library", kMaxMeshFileBytes);
    const std::string_view text = checked_text(bytes, file, "MTL");
    std::string current;
    for_each_line(text, [&](std::size_t number, std::string_view line) {
        const auto words = split_words(line);
        if (words.empty()) return;
        const auto fail = [&](const std::string& reason) {
            throw InputError(file.string(), "line " + std::to_string(number), reason);
        };
        const std::string_view keyword = words[0];
        if (keyword == "newmtl") {
            if (words.size() < 2) fail("newmtl names no material");
            current = std::string(words[1]);
            // A material the file leaves a color out of has 0 there, as MTL readers do.
            Material material;
            material.ambient = material.diffuse = material.specular = material.emission = glm::vec3(0.0f);
            material.shininess = 1.0f;
            materials.push_back(material);
            names.push_back(current);
            return;
        }
        const bool is_color = keyword == "Ka" || keyword == "Kd" || keyword == "Ks" || keyword == "Ke";
        if (!is_color && keyword != "Ns") return;  // textures, transparency, illum, ...
        if (materials.empty()) fail(std::string(keyword) + " before any newmtl");
        Material& material = materials.back();
        if (is_color) {
            glm::vec3* color = keyword == "Ka" ? &material.ambient
                    : keyword == "Kd" ? &material.diffuse
                    : keyword == "Ks" ? &material.specular
                                      : &material.emission;
            // r [g b]: one number is a grey.
            if (words.size() != 2 && words.size() != 4)
                fail(std::string(keyword) + " needs r g b (or one grey value), got " + std::to_string(words.size() - 1) +
                     " values");
            std::array<float, 3> rgb{};
            for (std::size_t i = 1; i < words.size(); ++i)
                if (!parse_float(words[i], rgb[i - 1]))
                    fail(std::string(keyword) + ": " + quoted(words[i]) + " is not a finite number");
            if (words.size() == 2) rgb[1] = rgb[2] = rgb[0];
            for (float channel : rgb)
                if (channel < 0.0f)
                    throw InputError(file.string(), "material \"" + current + "\"",
                                     std::string(keyword) + " channels must be finite and ≥ 0");
            *color = glm::vec3(rgb[0], rgb[1], rgb[2]);
        } else {
            if (words.size() != 2) fail("Ns needs one number");
            float shininess = 0.0f;
            if (!parse_float(words[1], shininess)) fail("Ns: " + quoted(words[1]) + " is not a finite number");
            // MTL files come from many exporters with their own ranges (Blender writes up to
            // 1000), so Ns is clamped rather than rejected; a scene file's shininess is checked strictly.
            material.shininess = std::clamp(shininess, 0.0f, kMaxShininess);
        }
    });
}

// -0 and +0 are the same point.
float without_negative_zero(float value) { return value == 0.0f ? 0.0f : value; }

}  // namespace

Mesh load_obj(const std::filesystem::path& path) {
    const std::string bytes = read_input_file(path, "mesh", kMaxMeshFileBytes);
    const std::string_view text = checked_text(bytes, path, "OBJ");
    const ObjContents obj = ObjParser(path).parse(text);
    const std::size_t face_count = obj.face_usemtl.size();
    if (face_count == 0)
        throw InputError(path.string(), "",
                         "no faces (f lines): " + std::to_string(obj.positions.size()) +
                             " vertices but nothing to draw; a point cloud or not an OBJ file?");

    Mesh mesh;
    for (const auto& [library, line] : obj.libraries) read_mtl(library, mesh.materials, mesh.material_names);
    // Each usemtl name resolved once, to the first material of that name.
    std::map<std::string, std::uint32_t> material_of;
    for (std::size_t i = 0; i < mesh.material_names.size(); ++i)
        material_of.try_emplace(mesh.material_names[i], static_cast<std::uint32_t>(i));
    std::vector<std::uint32_t> usemtl_material;
    for (std::size_t i = 0; i < obj.usemtl_names.size(); ++i) {
        const auto found = material_of.find(obj.usemtl_names[i]);
        if (found == material_of.end())
            throw InputError(path.string(), "line " + std::to_string(obj.usemtl_lines[i]),
                             "usemtl names \"" + obj.usemtl_names[i] + "\", which no material library defines");
        usemtl_material.push_back(found->second);
    }

    // Normals are kept only when every corner has one; otherwise the geometry stage computes
    // them all, so that a mesh never mixes given and computed normals.
    const bool has_normals =
        !obj.normals.empty() && std::none_of(obj.corner_normal.begin(), obj.corner_normal.end(),
                                             [](std::int64_t n) { return n < 0; });
    const bool uses_materials =
        std::any_of(obj.face_usemtl.begin(), obj.face_usemtl.end(), [](int id) { return id >= 0; });

    // Faces before any usemtl get GL's default material, appended after the MTL's.
    std::optional<std::uint32_t> default_material;
    const auto face_material = [&](int usemtl) -> std::uint32_t {
        if (usemtl >= 0) return usemtl_material[std::size_t(usemtl)];
        if (!default_material) {
            default_material = static_cast<std::uint32_t>(mesh.materials.size());
            mesh.materials.emplace_back();
            mesh.material_names.emplace_back();
        }
        return *default_material;
    };

    // A vertex as the mesh stores it: position, and normal when the file gives them. Compared
    // by value, so corners that repeat a position under another index share one vertex (the
    // Utah teapot repeats its patch seams), which the geometry stage needs to average normals.
    // An ordered map: no crafted set of values can make its lookups slow, as a hash could.
    std::map<std::array<float, 6>, std::uint32_t> vertex_of;
    const auto vertex = [&](std::size_t corner) -> std::uint32_t {
        std::array<float, 6> key{};
        const glm::vec3 p = obj.positions[obj.corner_position[corner]];
        for (int i = 0; i < 3; ++i) key[std::size_t(i)] = without_negative_zero(p[i]);
        if (has_normals) {
            const glm::vec3 n = obj.normals[std::size_t(obj.corner_normal[corner])];
            for (int i = 0; i < 3; ++i) key[std::size_t(3 + i)] = without_negative_zero(n[i]);
        }
        auto [it, inserted] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
        if (inserted) {
            mesh.positions.emplace_back(key[0], key[1], key[2]);
            if (has_normals) mesh.normals.emplace_back(key[3], key[4], key[5]);
        }
        return it->second;
    };

    for (std::size_t face = 0; face < face_count; ++face) {
        const std::size_t first = obj.face_first[face], end = obj.face_first[face + 1];
        // A fan from the first corner keeps the polygon's winding in every triangle.
        const std::uint32_t apex = vertex(first);
        for (std::size_t k = first + 1; k + 1 < end; ++k) {
            mesh.triangles.emplace_back(apex, vertex(k), vertex(k + 1));
            if (uses_materials) mesh.triangle_material.push_back(face_material(obj.face_usemtl[face]));
        }
    }
    if (!uses_materials) {
        // A library no face uses leaves the mesh without materials of its own.
        mesh.materials.clear();
        mesh.material_names.clear();
    }
    return mesh;
}

}  // namespace phongcl
