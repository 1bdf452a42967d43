// Stage 1, the scene: reads a scene file into a Scene, checking every value against what
// OpenGL's fixed function allows, so the later stages can trust what they are given.
#include "input_file.h"
#include "scene/animation_reader.h"
#include "scene/camera_matrices.h"
#include "scene/json_fields.h"
#include "scene/scene.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <map>
#include <set>

namespace phongcl {

namespace {

// Beyond this an image no longer fits comfortably in memory as a float G-buffer.
constexpr int kMaxImageSize = 16384;
// A forced subdivision level; each level multiplies the triangle count by four.
constexpr int kMaxTessellation = 1024;  // the finest level a primitive offers (geometry/primitives.h)
// How deep objects and arrays may nest in a scene file (a valid scene nests 5 deep).
constexpr std::size_t kMaxJsonDepth = 64;

const std::vector<std::string> kPrimitives = {"sphere", "plane", "box"};

class SceneReader {
public:
    SceneReader(const Json& root, const std::filesystem::path& source)
        : root_(root), source_(source), fields_(source.string()) {}

    Scene read() {
        Scene scene;
        scene.source = source_;
        fields_.expect_object(root_, "",
                              {"image", "camera", "lightModel", "depthCue", "materials", "lights", "objects", "animation"});
        if (auto* v = find_member(root_, "image")) scene.image = read_image(*v, "image");
        scene_width_ = scene.image.width;
        scene_height_ = scene.image.height;
        if (auto* v = find_member(root_, "camera")) scene.camera = read_camera(*v, "camera");
        if (auto* v = find_member(root_, "lightModel")) scene.light_model = read_light_model(*v, "lightModel");
        if (auto* v = find_member(root_, "depthCue")) scene.depth_cue = read_depth_cue(*v, "depthCue");
        if (auto* v = find_member(root_, "materials")) read_named_materials(*v, "materials", scene);
        if (auto* v = find_member(root_, "lights")) {
            fields_.expect_array(*v, "lights");
            for (std::size_t i = 0; i < v->size(); ++i)
                scene.lights.push_back(read_light((*v)[i], element_path("lights", i)));
        }
        if (auto* v = find_member(root_, "objects")) {
            fields_.expect_array(*v, "objects");
            for (std::size_t i = 0; i < v->size(); ++i)
                scene.objects.push_back(read_object((*v)[i], element_path("objects", i), scene));
        }
        // Keys are checked as the camera is, so a key the scene camera's checks would refuse
        // is refused by name before any frame is rendered.
        if (auto* v = find_member(root_, "animation"))
            scene.animation = read_animation(*v, "animation", scene, fields_,
                                             [this](const Camera& camera, const Json& node, const std::string& path) {
                                                 check_view(camera, node, path);
                                             });
        return scene;
    }

private:
    ImageSettings read_image(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path, {"width", "height", "background"});
        ImageSettings image;
        if (auto* v = find_member(node, "width"))
            image.width = fields_.integer_in(*v, member_path(path, "width"), 1, kMaxImageSize);
        if (auto* v = find_member(node, "height"))
            image.height = fields_.integer_in(*v, member_path(path, "height"), 1, kMaxImageSize);
        if (auto* v = find_member(node, "background")) image.background = fields_.unit_color(*v, member_path(path, "background"));
        return image;
    }

    Camera read_camera(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path, {"eye", "target", "up", "fovy", "near", "far", "ortho"});
        Camera camera;
        if (auto* v = find_member(node, "eye")) camera.eye = fields_.vec3(*v, member_path(path, "eye"));
        if (auto* v = find_member(node, "target")) camera.target = fields_.vec3(*v, member_path(path, "target"));
        if (auto* v = find_member(node, "up")) camera.up = fields_.vec3(*v, member_path(path, "up"));
        if (auto* v = find_member(node, "fovy")) {
            camera.fovy = fields_.number(*v, member_path(path, "fovy"));
            if (!(camera.fovy > 0.0f && camera.fovy < 180.0f))
                fields_.fail(member_path(path, "fovy"), "must be in (0, 180) degrees, got " + format_number(camera.fovy));
        }
        if (auto* v = find_member(node, "near")) {
            camera.near = fields_.number(*v, member_path(path, "near"));
            if (!(camera.near > 0.0f))
                fields_.fail(member_path(path, "near"), "must be > 0, got " + format_number(camera.near));
        }
        if (auto* v = find_member(node, "far")) camera.far = fields_.number(*v, member_path(path, "far"));
        if (!(camera.far > camera.near)) {
            // Blame the key the file gave: a near beyond the default far is the near's fault.
            const char* key = find_member(node, "far") ? "far" : "near";
            fields_.fail(member_path(path, key), "far (" + format_number(camera.far) +
                                                     ") must be greater than near (" +
                                                     format_number(camera.near) + ")");
        }
        if (auto* v = find_member(node, "ortho")) {
            const std::string ortho_path = member_path(path, "ortho");
            camera.ortho = fields_.vec4(*v, ortho_path);
            if ((*camera.ortho)[0] == (*camera.ortho)[1]) fields_.fail(ortho_path, "left and right must differ");
            if ((*camera.ortho)[2] == (*camera.ortho)[3]) fields_.fail(ortho_path, "bottom and top must differ");
        }
        check_view(camera, node, path);
        return camera;
    }

    // The look-at and the projection of `camera` (read from `node` at `path`, which names the
    // key to blame) must be well defined in float.
    void check_view(const Camera& camera, const Json& node, const std::string& path) const {
        // Decided in double, so that a float overflow or underflow is not mistaken for a zero
        // or parallel vector; then the float matrices the renderer builds must be finite.
        const glm::dvec3 view_d = glm::dvec3(camera.target) - glm::dvec3(camera.eye);
        const glm::dvec3 up_d(camera.up);
        const std::string eye_or_target = member_path(path, find_member(node, "target") ? "target" : "eye");
        if (glm::length(view_d) == 0.0) fields_.fail(eye_or_target, "eye and target must differ");
        if (glm::length(up_d) == 0.0) fields_.fail(member_path(path, "up"), "must not be the zero vector");
        // sin of the angle between up and the view direction; below this look-at has no
        // well-defined right vector.
        const double sine = glm::length(glm::cross(glm::normalize(view_d), glm::normalize(up_d)));
        if (!(sine > 1e-4))
            fields_.fail(member_path(path, "up"), "must not be parallel to the view direction (target - eye)");
        const auto finite = [](const glm::mat4& m) {
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (!std::isfinite(m[c][r])) return false;
            return true;
        };
        const glm::vec3 view = camera.target - camera.eye;
        if (!std::isfinite(glm::dot(view, view)))
            fields_.fail(eye_or_target, "target - eye overflows float math (its length is " +
                                            format_number(glm::length(view_d)) + "): move eye and target closer");
        if (!finite(view_from_world(camera)))
            fields_.fail(member_path(path, "up"), "too small or too large for float math (its length is " +
                                                      format_number(glm::length(up_d)) + "): the view matrix is not finite");
        const float aspect = float(scene_width_) / float(scene_height_);
        const glm::mat4 clip = clip_from_view(camera, aspect);
        if (!finite(clip) || !(std::abs(glm::determinant(clip)) > 0.0f))
            fields_.fail(member_path(path, camera.ortho ? "ortho" : "near"),
                         "the projection matrix overflows or underflows float math (it is not finite or not invertible)");
        if (!camera.ortho) {
            // Window depth of the far plane and of half its distance: equal in float, the depth
            // test cannot order anything in the far half of the view (near 1e-8 drew nothing).
            const auto depth = [&](float distance) {
                const glm::vec4 p = clip * glm::vec4(0.0f, 0.0f, -distance, 1.0f);
                return p.z / p.w;
            };
            if (!(depth(camera.far * 0.5f) < depth(camera.far)))
                fields_.fail(member_path(path, find_member(node, "near") ? "near" : "far"),
                             "far / near = " + format_number(float(double(camera.far) / camera.near)) +
                                 " leaves a float depth no precision (it cannot order depths between far/2 and "
                                 "far); keep far / near below about 1e7");
        }
    }

    LightModel read_light_model(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path, {"ambient", "localViewer", "specularModel", "twoSide"});
        LightModel model;
        if (auto* v = find_member(node, "ambient")) model.ambient = fields_.color(*v, member_path(path, "ambient"));
        if (auto* v = find_member(node, "localViewer"))
            model.local_viewer = fields_.boolean(*v, member_path(path, "localViewer"));
        if (auto* v = find_member(node, "specularModel"))
            model.specular_model = fields_.choice(*v, member_path(path, "specularModel"), {"phong", "blinn"}) == "blinn"
                                       ? SpecularModel::blinn
                                       : SpecularModel::phong;
        if (auto* v = find_member(node, "twoSide")) model.two_side = fields_.boolean(*v, member_path(path, "twoSide"));
        return model;
    }

    DepthCue read_depth_cue(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path, {"zf", "zb", "sf", "sb", "color"});
        DepthCue cue;
        if (auto* v = find_member(node, "zf")) cue.zf = fields_.number(*v, member_path(path, "zf"));
        if (auto* v = find_member(node, "zb")) cue.zb = fields_.number(*v, member_path(path, "zb"));
        if (auto* v = find_member(node, "sf")) cue.sf = fields_.number_in(*v, member_path(path, "sf"), 0.0f, 1.0f);
        if (auto* v = find_member(node, "sb")) cue.sb = fields_.number_in(*v, member_path(path, "sb"), 0.0f, 1.0f);
        if (auto* v = find_member(node, "color")) cue.color = fields_.unit_color(*v, member_path(path, "color"));
        if (cue.zf == cue.zb)
            fields_.fail(member_path(path, find_member(node, "zb") ? "zb" : "zf"), "zf and zb must differ");
        // s0 is held to [sb, sf]; with sb above sf that interval would be empty.
        if (cue.sb > cue.sf)
            fields_.fail(member_path(path, find_member(node, "sb") ? "sb" : "sf"),
                         "sb (" + format_number(cue.sb) + ") must not exceed sf (" + format_number(cue.sf) + ")");
        return cue;
    }

    Material read_material(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path, {"ambient", "diffuse", "specular", "emission", "shininess"});
        Material material;
        if (auto* v = find_member(node, "ambient")) material.ambient = fields_.color(*v, member_path(path, "ambient"));
        if (auto* v = find_member(node, "diffuse")) material.diffuse = fields_.color(*v, member_path(path, "diffuse"));
        if (auto* v = find_member(node, "specular")) material.specular = fields_.color(*v, member_path(path, "specular"));
        if (auto* v = find_member(node, "emission")) material.emission = fields_.color(*v, member_path(path, "emission"));
        if (auto* v = find_member(node, "shininess"))
            material.shininess = fields_.number_in(*v, member_path(path, "shininess"), 0.0f, kMaxShininess);
        return material;
    }

    void read_named_materials(const Json& node, const std::string& path, Scene& scene) const {
        fields_.expect_object(node, path);
        for (auto it = node.begin(); it != node.end(); ++it) {
            // "" marks an inline material in Scene::material_names.
            if (it.key().empty()) fields_.fail(path, "a material name must not be empty");
            // The material table names the materials it makes for one object after the object
            // ("objects[2].material"), and a G-buffer file finds materials by those names.
            if (it.key().rfind(kObjectMaterialPrefix, 0) == 0)
                fields_.fail(member_path(path, it.key()), std::string("names beginning with \"") +
                                                               kObjectMaterialPrefix +
                                                               "\" are reserved for the materials of single objects");
            scene.materials.push_back(read_material(it.value(), member_path(path, it.key())));
            scene.material_names.push_back(it.key());
            material_index_.emplace(it.key(), static_cast<int>(scene.materials.size() - 1));
        }
    }

    Light read_light(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path,
                              {"ambient", "diffuse", "specular", "position", "spotDirection", "spotExponent",
                               "spotCutoff", "constantAttenuation", "linearAttenuation", "quadraticAttenuation"});
        Light light;
        if (auto* v = find_member(node, "ambient")) light.ambient = fields_.color(*v, member_path(path, "ambient"));
        if (auto* v = find_member(node, "diffuse")) light.diffuse = fields_.color(*v, member_path(path, "diffuse"));
        if (auto* v = find_member(node, "specular")) light.specular = fields_.color(*v, member_path(path, "specular"));
        if (auto* v = find_member(node, "position")) {
            const std::string position_path = member_path(path, "position");
            light.position = fields_.vec4(*v, position_path);
            if (light.position.w != 0.0f && light.position.w != 1.0f)
                fields_.fail(element_path(position_path, 3), "w must be 0 (directional) or 1 (positional), got " +
                                                                  format_number(light.position.w));
            if (light.position.w == 0.0f && glm::length(glm::vec3(light.position)) == 0.0f)
                fields_.fail(position_path, "a directional light (w = 0) needs a non-zero direction");
        }
        if (auto* v = find_member(node, "spotDirection")) {
            light.spot_direction = fields_.vec3(*v, member_path(path, "spotDirection"));
            if (glm::length(light.spot_direction) == 0.0f)
                fields_.fail(member_path(path, "spotDirection"), "must not be the zero vector");
        }
        if (auto* v = find_member(node, "spotExponent"))
            light.spot_exponent = fields_.number_in(*v, member_path(path, "spotExponent"), 0.0f, 128.0f);
        if (auto* v = find_member(node, "spotCutoff")) {
            light.spot_cutoff = fields_.number(*v, member_path(path, "spotCutoff"));
            if (!((light.spot_cutoff >= 0.0f && light.spot_cutoff <= 90.0f) || light.spot_cutoff == 180.0f))
                fields_.fail(member_path(path, "spotCutoff"),
                             "must be in [0, 90] or exactly 180, got " + format_number(light.spot_cutoff));
        }
        const std::pair<const char*, float*> attenuations[] = {
            {"constantAttenuation", &light.constant_attenuation},
            {"linearAttenuation", &light.linear_attenuation},
            {"quadraticAttenuation", &light.quadratic_attenuation}};
        for (const auto& [key, value] : attenuations) {
            if (auto* v = find_member(node, key)) {
                *value = fields_.number(*v, member_path(path, key));
                if (*value < 0.0f) fields_.fail(member_path(path, key), "must be ≥ 0, got " + format_number(*value));
            }
        }
        if (light.constant_attenuation == 0.0f && light.linear_attenuation == 0.0f &&
            light.quadratic_attenuation == 0.0f)
            fields_.fail(member_path(path, "constantAttenuation"),
                         "the attenuation coefficients must not all be zero (the light would be divided by zero)");
        return light;
    }

    Transform read_transform(const Json& node, const std::string& path) const {
        fields_.expect_object(node, path, {"translate", "rotate", "scale"});
        Transform transform;
        if (auto* v = find_member(node, "translate")) transform.translate = fields_.vec3(*v, member_path(path, "translate"));
        if (auto* v = find_member(node, "rotate")) transform.rotate_degrees = fields_.vec3(*v, member_path(path, "rotate"));
        if (auto* v = find_member(node, "scale")) {
            const std::string scale_path = member_path(path, "scale");
            transform.scale = fields_.vec3(*v, scale_path);
            for (int i = 0; i < 3; ++i)
                if (transform.scale[i] == 0.0f)
                    fields_.fail(element_path(scale_path, static_cast<std::size_t>(i)),
                                 "must not be 0 (it would flatten the object and leave its normals undefined)");
        }
        return transform;
    }

    int read_object_material(const Json& node, const std::string& path, Scene& scene) const {
        if (node.is_string()) {
            const std::string name = node.get<std::string>();
            if (const auto found = material_index_.find(name); !name.empty() && found != material_index_.end())
                return found->second;
            std::vector<std::string> named;
            for (const auto& n : scene.material_names)
                if (!n.empty()) named.push_back(n);
            std::string reason = "unknown material \"" + name + "\"";
            const std::string suggestion = closest_name(name, named);
            if (!suggestion.empty()) reason += " (did you mean " + suggestion + "?)";
            else if (named.empty()) reason += " (the scene defines no materials)";
            fields_.fail(path, reason);
        }
        if (!node.is_object())
            fields_.fail(path, "must be a material name or a material object, got " +
                                   std::string(node.is_number() ? "number" : node.type_name()));
        scene.materials.push_back(read_material(node, path));
        scene.material_names.emplace_back();
        return static_cast<int>(scene.materials.size() - 1);
    }

    std::filesystem::path resolve_mesh(const std::string& mesh, const std::string& path) const {
        if (mesh.empty()) fields_.fail(path, "must name a primitive (sphere, plane, box) or an OBJ file");
        std::filesystem::path file = mesh;
        if (file.is_relative()) file = source_.parent_path() / file;
        file = file.lexically_normal();
        if (const std::string problem = not_a_regular_file(file); problem == "does not exist") {
            std::string reason = "mesh file not found: " + file.string();
            const std::string suggestion = closest_name(mesh, kPrimitives);
            if (!suggestion.empty()) reason += " (did you mean the primitive " + suggestion + "?)";
            fields_.fail(path, reason);
        } else if (!problem.empty()) {
            fields_.fail(path, "the mesh " + file.string() + " " + problem + ", not an OBJ file");
        }
        return file;
    }

    Object read_object(const Json& node, const std::string& path, Scene& scene) const {
        fields_.expect_object(node, path,
                              {"mesh", "material", "backMaterial", "transform", "color", "colorMaterial", "cull",
                               "tessellation", "creaseAngle"});
        Object object;
        const std::string mesh_path = member_path(path, "mesh");
        const Json* mesh = find_member(node, "mesh");
        if (!mesh) fields_.fail(mesh_path, "missing: every object needs a mesh");
        object.mesh = fields_.string(*mesh, mesh_path);
        const bool primitive = std::find(kPrimitives.begin(), kPrimitives.end(), object.mesh) != kPrimitives.end();
        if (!primitive) object.mesh_path = resolve_mesh(object.mesh, mesh_path);

        if (auto* v = find_member(node, "material")) object.material = read_object_material(*v, member_path(path, "material"), scene);
        if (auto* v = find_member(node, "backMaterial"))
            object.back_material = read_object_material(*v, member_path(path, "backMaterial"), scene);
        if (auto* v = find_member(node, "transform")) object.transform = read_transform(*v, member_path(path, "transform"));
        if (auto* v = find_member(node, "color")) object.color = fields_.color(*v, member_path(path, "color"));
        if (auto* v = find_member(node, "colorMaterial")) {
            static const std::map<std::string, ColorMaterialMode> modes = {
                {"ambientAndDiffuse", ColorMaterialMode::ambient_and_diffuse},
                {"diffuse", ColorMaterialMode::diffuse},
                {"ambient", ColorMaterialMode::ambient},
                {"specular", ColorMaterialMode::specular},
                {"emission", ColorMaterialMode::emission}};
            object.color_material = modes.at(fields_.choice(
                *v, member_path(path, "colorMaterial"), {"ambientAndDiffuse", "diffuse", "ambient", "specular", "emission"}));
        }
        if (auto* v = find_member(node, "cull")) {
            const std::string cull = fields_.choice(*v, member_path(path, "cull"), {"back", "front", "none"});
            object.cull = cull == "back" ? CullFace::back : cull == "front" ? CullFace::front : CullFace::none;
        }
        if (auto* v = find_member(node, "tessellation")) {
            if (!primitive)
                fields_.fail(member_path(path, "tessellation"),
                             "applies only to the primitives sphere, plane and box, not to an OBJ mesh");
            object.tessellation = fields_.integer_in(*v, member_path(path, "tessellation"), 1, kMaxTessellation);
        }
        if (auto* v = find_member(node, "creaseAngle"))
            object.crease_angle_degrees = fields_.number_in(*v, member_path(path, "creaseAngle"), 0.0f, 180.0f);
        return object;
    }

    const Json& root_;
    std::filesystem::path source_;
    JsonFields fields_;
    // Each named material's index: an object's lookup by name is not a scan of all of them.
    mutable std::map<std::string, int> material_index_;
    int scene_width_ = 640, scene_height_ = 480;  // the camera's projection needs the aspect
};

// Line and column (both from 1) of the character at byte offset `byte` (from 0).
std::string line_and_column(const std::string& text, std::size_t byte) {
    byte = std::min(byte, text.size());
    std::size_t line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < byte; ++i) {
        if (text[i] == '\n') {
            ++line;
            line_start = i + 1;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(byte - line_start + 1);
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line 3,
// column 7: " prefix, since the InputError states the position itself.
std::string bare_reason(const std::string& what) {
    std::string reason = what;
    if (auto bracket = reason.find("] "); reason.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos)
        reason = reason.substr(bracket + 2);
    if (reason.rfind("parse error at ", 0) == 0)
        if (auto colon = reason.find(": "); colon != std::string::npos) reason = reason.substr(colon + 2);
    return reason;
}

// Builds the document from nlohmann's SAX events. nlohmann's own builder inserts each key of
// an ordered object with a linear search for a duplicate, so an object of n keys took n²/2
// string comparisons (300,000 keys: minutes); here each open object keeps its keys in an
// ordered set, a duplicate key is an error rather than a silent overwrite, and nesting is
// limited before it can exhaust the stack.
class DocumentBuilder : public nlohmann::json_sax<Json> {
public:
    DocumentBuilder(const std::string& text, const std::filesystem::path& source) : text_(text), source_(source) {}

    Json& root() { return root_; }

    bool null() override { return add(Json(nullptr)); }
    bool boolean(bool value) override { return add(Json(value)); }
    bool number_integer(number_integer_t value) override { return add(Json(value)); }
    bool number_unsigned(number_unsigned_t value) override { return add(Json(value)); }
    bool number_float(number_float_t value, const string_t& literal) override {
        if (!std::isfinite(value)) refuse_overflow(literal, text_.find(literal));
        return add(Json(value));
    }
    bool string(string_t& value) override { return add(Json(std::move(value))); }
    bool binary(binary_t& value) override { return add(Json::binary(std::move(value))); }
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }
    bool key(string_t& key) override {
        Frame& frame = stack_.back();
        const bool first = frame.keys.insert(key).second;
        frame.key = std::move(key);
        if (!first) throw InputError(source_.string(), path(), "duplicate key (a JSON object names each key once)");
        return true;
    }
    bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) override {
        // `byte` counts the characters read, the offending one included.
        std::size_t at = byte == 0 ? 0 : byte - 1;
        const std::string reason = bare_reason(e.what());
        // A number too large for a double: point at where its literal starts.
        const std::string overflow = "number overflow parsing '";
        if (reason.rfind(overflow, 0) == 0 && reason.size() > overflow.size() + 1) {
            const std::string literal = reason.substr(overflow.size(), reason.size() - overflow.size() - 1);
            if (const auto start = text_.rfind(literal, at); start != std::string::npos) at = start;
            refuse_overflow(literal, at);
        }
        throw InputError(source_.string(), line_and_column(text_, at), "invalid JSON: " + reason);
    }

private:
    struct Frame {
        Json* value;
        std::set<std::string> keys;  // of an object, so far
        std::string key;             // of an object: the key of the value coming next
    };

    // A number too large for a double, spelt `literal` at byte `at`. nlohmann refuses it in
    // place of the value, before the reader sees one, so the key is named here: a number that
    // fits a double but not a float (1e39) is named by its key too (JsonFields::number). The
    // reason does not say "float": the key may want a whole number (image.width), and which
    // the lexer cannot know. The position stays: it finds the number in a scene written on one
    // line.
    [[noreturn]] void refuse_overflow(const std::string& literal, std::size_t at) const {
        const std::string position = at == std::string::npos ? "" : line_and_column(text_, at);
        const std::string key = stack_.empty() ? "" : path();  // "" at the root
        if (key.empty())
            throw InputError(source_.string(), position, "number overflow: " + literal + " is too large for a double");
        throw InputError(source_.string(), key,
                         "must be a finite number, got " + literal +
                             ", too large even for a double" + (position.empty() ? "" : " (" + position + ")"));
    }

    // The JSON path of the value being read, as the scene reader names keys.
    std::string path() const {
        std::string result;
        for (std::size_t i = 0; i < stack_.size(); ++i) {
            const Frame& frame = stack_[i];
            // An open container below the top holds its open child last; the top's next
            // element is yet to come.
            const std::size_t elements = frame.value->size();
            if (frame.value->is_object()) result = member_path(result, frame.key);
            else result = element_path(result, i + 1 < stack_.size() ? elements - 1 : elements);
        }
        return result;
    }

    Json* place(Json&& value) {
        if (stack_.empty()) {
            root_ = std::move(value);
            return &root_;
        }
        Json& parent = *stack_.back().value;
        if (parent.is_array()) {
            parent.get_ref<Json::array_t&>().push_back(std::move(value));
            return &parent.get_ref<Json::array_t&>().back();
        }
        // ordered_map is a vector of pairs; key() has already refused a duplicate, so the
        // pair is appended without ordered_map's linear search for one.
        auto& members = static_cast<std::vector<std::pair<const std::string, Json>>&>(
            parent.get_ref<Json::object_t&>());
        members.emplace_back(stack_.back().key, std::move(value));
        return &members.back().second;
    }

    bool add(Json&& value) {
        place(std::move(value));
        return true;
    }

    bool open(Json&& container) {
        if (stack_.size() >= kMaxJsonDepth)
            throw InputError(source_.string(), path(),
                             "nested more than " + std::to_string(kMaxJsonDepth) +
                                 " levels deep (a scene needs 5; the limit keeps the reader's stack bounded)");
        Json* placed = place(std::move(container));
        stack_.push_back(Frame{placed, {}, {}});
        return true;
    }

    bool close() {
        stack_.pop_back();
        return true;
    }

    const std::string& text_;
    std::filesystem::path source_;
    Json root_;
    std::vector<Frame> stack_;
};

}  // namespace

Scene parse_scene(const std::string& json_text, const std::filesystem::path& source) {
    // nlohmann's reader takes a NUL byte for the end of the input, which would accept whatever
    // follows it; a scene file is text, and nothing may follow its one JSON value.
    if (const auto nul = json_text.find('\0'); nul != std::string::npos)
        throw InputError(source.string(), line_and_column(json_text, nul),
                         "not a text scene file: found a NUL byte (nothing may follow the JSON value)");
    DocumentBuilder builder(json_text, source);
    Json::sax_parse(json_text, &builder, nlohmann::detail::input_format_t::json, /*strict=*/true);
    return SceneReader(builder.root(), source).read();
}

Scene load_scene(const std::filesystem::path& path) {
    return parse_scene(read_input_file(path, "scene", kMaxSceneFileBytes), path);
}

}  // namespace phongcl
