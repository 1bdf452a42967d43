// Stage 1, the scene: reading OBJ meshes (and their MTL materials) from disk.
//
// tinyobjloader does the parsing. It is lenient where we want to be strict: a `v` line with
// too few numbers reads as zeros, an index past the end is only a warning without its line.
// So a short scan of our own checks the `v`, `vn`, `vt`, `f`, `mtllib` and `usemtl` lines
// first, to name the line of the first problem.
#include "scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace phongcl {

namespace {

std::vector<std::string> split_whitespace(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> tokens;
    for (std::string token; in >> token;) tokens.push_back(token);
    return tokens;
}

bool parse_finite(const std::string& token, double& value) {
    char* end = nullptr;
    value = std::strtod(token.c_str(), &end);
    return end != token.c_str() && *end == '\0' && std::isfinite(value);
}

struct ObjCounts {
    long positions = 0;
    long texcoords = 0;
    long normals = 0;
};

class ObjScan {
public:
    explicit ObjScan(const std::filesystem::path& file) : file_(file) {}

    void scan(const std::string& text) {
        std::istringstream in(text);
        std::string line;
        for (std::size_t number = 1; std::getline(in, line); ++number) {
            line_ = number;
            const auto tokens = split_whitespace(line);
            if (tokens.empty()) continue;
            const std::string& keyword = tokens[0];
            if (keyword == "v") {
                check_numbers(tokens, 3, 7, "a vertex (v) needs x y z");
                ++counts_.positions;
            } else if (keyword == "vn") {
                check_numbers(tokens, 3, 3, "a normal (vn) needs x y z");
                ++counts_.normals;
            } else if (keyword == "vt") {
                check_numbers(tokens, 1, 3, "a texture coordinate (vt) needs u [v [w]]");
                ++counts_.texcoords;
            } else if (keyword == "f") {
                check_face(tokens);
            } else if (keyword == "mtllib") {
                check_material_libraries(tokens);
            } else if (keyword == "usemtl" && tokens.size() >= 2) {
                used_materials_.try_emplace(tokens[1], number);
            }
        }
    }

    // Each material name a `usemtl` line names, with the first line naming it.
    const std::unordered_map<std::string, std::size_t>& used_materials() const { return used_materials_; }

private:
    [[noreturn]] void fail(const std::string& reason) const {
        throw InputError(file_.string(), "line " + std::to_string(line_), reason);
    }

    void check_numbers(const std::vector<std::string>& tokens, std::size_t least, std::size_t most,
                       const std::string& expected) const {
        const std::size_t count = tokens.size() - 1;
        if (count < least || count > most)
            fail(expected + ", got " + std::to_string(count) + " value" + (count == 1 ? "" : "s"));
        for (std::size_t i = 1; i < tokens.size(); ++i) {
            double value = 0.0;
            if (!parse_finite(tokens[i], value)) fail("\"" + tokens[i] + "\" is not a finite number");
        }
    }

    // One index of a face corner: 1-based, or negative counting back from the last one read.
    void check_index(const std::string& text, long count, const char* what, const char* plural) const {
        char* end = nullptr;
        const long index = std::strtol(text.c_str(), &end, 10);
        if (text.empty() || *end != '\0') fail("\"" + text + "\" is not a " + std::string(what) + " index");
        const long resolved = index > 0 ? index - 1 : count + index;
        if (index == 0 || resolved < 0 || resolved >= count)
            fail(std::string(what) + " index " + text + " is out of range: " + std::to_string(count) + " " +
                 (count == 1 ? what : plural) + " defined so far");
    }

    void check_face(const std::vector<std::string>& tokens) const {
        if (tokens.size() < 4)
            fail("a face (f) needs at least 3 corners, got " + std::to_string(tokens.size() - 1));
        for (std::size_t i = 1; i < tokens.size(); ++i) {
            // v, v/vt, v//vn or v/vt/vn
            std::vector<std::string> parts;
            std::stringstream corner(tokens[i]);
            for (std::string part; std::getline(corner, part, '/');) parts.push_back(part);
            if (!tokens[i].empty() && tokens[i].back() == '/') parts.emplace_back();
            if (parts.empty() || parts.size() > 3) fail("\"" + tokens[i] + "\" is not a face corner");
            check_index(parts[0], counts_.positions, "vertex", "vertices");
            if (parts.size() >= 2 && !(parts.size() == 3 && parts[1].empty()))
                check_index(parts[1], counts_.texcoords, "texture coordinate", "texture coordinates");
            if (parts.size() == 3) check_index(parts[2], counts_.normals, "normal", "normals");
        }
    }

    void check_material_libraries(const std::vector<std::string>& tokens) const {
        if (tokens.size() < 2) fail("mtllib names no file");
        for (std::size_t i = 1; i < tokens.size(); ++i) {
            const auto library = file_.parent_path() / tokens[i];
            std::error_code error;
            if (!std::filesystem::is_regular_file(library, error))
                fail("material library not found: " + library.string());
        }
    }

    std::filesystem::path file_;
    std::size_t line_ = 0;
    ObjCounts counts_;
    std::unordered_map<std::string, std::size_t> used_materials_;
};

Material material_from_mtl(const tinyobj::material_t& mtl, const std::filesystem::path& file) {
    const auto color = [&](const tinyobj::real_t* rgb, const char* key) {
        for (int i = 0; i < 3; ++i)
            if (!(std::isfinite(rgb[i]) && rgb[i] >= 0))
                throw InputError(file.string(), "material \"" + mtl.name + "\"",
                                 std::string(key) + " channels must be finite and ≥ 0");
        return glm::vec3(rgb[0], rgb[1], rgb[2]);
    };
    Material material;
    material.ambient = color(mtl.ambient, "Ka");
    material.diffuse = color(mtl.diffuse, "Kd");
    material.specular = color(mtl.specular, "Ks");
    material.emission = color(mtl.emission, "Ke");
    if (!std::isfinite(mtl.shininess))
        throw InputError(file.string(), "material \"" + mtl.name + "\"", "Ns must be finite");
    // MTL files come from many exporters with their own ranges (Blender writes up to 1000),
    // so Ns is clamped rather than rejected; a scene file's shininess is checked strictly.
    material.shininess = std::clamp(static_cast<float>(mtl.shininess), 0.0f, kMaxShininess);
    return material;
}

// A vertex as the mesh stores it: position, and normal when the file gives them. Compared by
// value, so corners that repeat a position under another index share one vertex (the Utah
// teapot repeats its patch seams), which the geometry stage needs to average normals.
struct VertexKey {
    std::array<float, 6> values{};
    bool operator==(const VertexKey& other) const { return values == other.values; }
};

struct VertexKeyHash {
    std::size_t operator()(const VertexKey& key) const {
        std::size_t hash = 0;
        for (float value : key.values) {
            std::uint32_t bits = 0;
            std::memcpy(&bits, &value, sizeof bits);
            hash = hash * 1000003u ^ bits;
        }
        return hash;
    }
};

// -0 and +0 are the same point.
float without_negative_zero(float value) { return value == 0.0f ? 0.0f : value; }

}  // namespace

Mesh load_obj(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::error_code error;
    if (!in || !std::filesystem::is_regular_file(path, error))
        throw InputError(path.string(), "", "cannot open the mesh file");
    std::ostringstream text_stream;
    text_stream << in.rdbuf();
    const std::string text = text_stream.str();

    ObjScan scan(path);
    scan.scan(text);

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> mtl_materials;
    std::string warning;
    std::string message;
    std::istringstream obj_stream(text);
    tinyobj::MaterialFileReader material_reader(path.parent_path().string());
    // Our own fan triangulation: tinyobjloader splits quads along the shorter diagonal.
    if (!tinyobj::LoadObj(&attrib, &shapes, &mtl_materials, &warning, &message, &obj_stream, &material_reader,
                          /*triangulate=*/false, /*default_vcols_fallback=*/false))
        throw InputError(path.string(), "", message.empty() ? "cannot parse the mesh file" : message);

    Mesh mesh;
    for (const auto& mtl : mtl_materials) {
        mesh.materials.push_back(material_from_mtl(mtl, path));
        mesh.material_names.push_back(mtl.name);
    }
    for (const auto& [name, line] : scan.used_materials()) {
        if (std::none_of(mtl_materials.begin(), mtl_materials.end(),
                         [&](const tinyobj::material_t& m) { return m.name == name; }))
            throw InputError(path.string(), "line " + std::to_string(line),
                             "usemtl names \"" + name + "\", which no material library defines");
    }

    // Normals are kept only when every corner has one; otherwise the geometry stage computes
    // them all, so that a mesh never mixes given and computed normals.
    bool has_normals = !attrib.normals.empty();
    bool uses_materials = false;
    for (const auto& shape : shapes) {
        for (const auto& corner : shape.mesh.indices) has_normals = has_normals && corner.normal_index >= 0;
        for (int id : shape.mesh.material_ids) uses_materials = uses_materials || id >= 0;
    }

    // Faces before any usemtl get GL's default material, appended after the MTL's.
    std::optional<std::uint32_t> default_material;
    const auto face_material = [&](int id) -> std::uint32_t {
        if (id >= 0) return static_cast<std::uint32_t>(id);
        if (!default_material) {
            default_material = static_cast<std::uint32_t>(mesh.materials.size());
            mesh.materials.emplace_back();
            mesh.material_names.emplace_back();
        }
        return *default_material;
    };

    std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> vertex_of;
    const auto vertex = [&](const tinyobj::index_t& corner) -> std::uint32_t {
        VertexKey key;
        for (int i = 0; i < 3; ++i)
            key.values[i] = without_negative_zero(attrib.vertices[3 * corner.vertex_index + i]);
        if (has_normals)
            for (int i = 0; i < 3; ++i)
                key.values[3 + i] = without_negative_zero(attrib.normals[3 * corner.normal_index + i]);
        auto [it, inserted] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(mesh.positions.size()));
        if (inserted) {
            mesh.positions.emplace_back(key.values[0], key.values[1], key.values[2]);
            if (has_normals) mesh.normals.emplace_back(key.values[3], key.values[4], key.values[5]);
        }
        return it->second;
    };

    for (const auto& shape : shapes) {
        std::size_t first = 0;
        for (std::size_t face = 0; face < shape.mesh.num_face_vertices.size(); ++face) {
            const std::size_t corners = shape.mesh.num_face_vertices[face];
            // A fan from the first corner keeps the polygon's winding in every triangle.
            const std::uint32_t apex = vertex(shape.mesh.indices[first]);
            for (std::size_t k = 1; k + 1 < corners; ++k) {
                mesh.triangles.emplace_back(apex, vertex(shape.mesh.indices[first + k]),
                                            vertex(shape.mesh.indices[first + k + 1]));
                if (uses_materials) mesh.triangle_material.push_back(face_material(shape.mesh.material_ids[face]));
            }
            first += corners;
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
