// Stage 1, the scene: scene files parse into OpenGL's defaults and every bad value is named.
#include "scene/scene.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace phongcl;
using phongcl::testing::TempFolder;

namespace {

const std::filesystem::path kSceneDir = PHONGCL_SCENE_DIR;
// A scene "in" the repository's scenes folder, so meshes/teapot.obj resolves.
const std::filesystem::path kSource = kSceneDir / "test.json";

bool same(const glm::vec3& a, const glm::vec3& b) { return a == b; }
bool same(const glm::vec4& a, const glm::vec4& b) { return a == b; }

// The InputError that parsing `text` throws; fails the test when it throws none.
InputError error_of(const std::string& text) {
    try {
        parse_scene(text, kSource);
    } catch (const InputError& e) {
        return e;
    }
    FAIL("no InputError for: " << text);
    throw std::logic_error("unreachable");
}

struct RejectCase {
    const char* rule;
    std::string json;
    std::string where;   // the JSON path the message must name
    std::string reason;  // a part of the reason
};

}  // namespace

TEST_CASE("An empty scene takes OpenGL's defaults for image, camera and light model", "[scene]") {
    const Scene scene = parse_scene("{}", kSource);
    CHECK(scene.source == kSource);
    CHECK(scene.image.width == 640);
    CHECK(scene.image.height == 480);
    CHECK(same(scene.image.background, {0, 0, 0}));

    CHECK(same(scene.camera.eye, {0, 0, 5}));
    CHECK(same(scene.camera.target, {0, 0, 0}));
    CHECK(same(scene.camera.up, {0, 1, 0}));
    CHECK(scene.camera.fovy == 45.0f);
    CHECK(scene.camera.near == 0.1f);
    CHECK(scene.camera.far == 100.0f);
    CHECK_FALSE(scene.camera.ortho.has_value());

    CHECK(same(scene.light_model.ambient, {0.2f, 0.2f, 0.2f}));
    CHECK(scene.light_model.local_viewer == false);
    CHECK(scene.light_model.specular_model == SpecularModel::phong);
    CHECK(scene.light_model.two_side == true);

    CHECK_FALSE(scene.depth_cue.has_value());
    CHECK(scene.materials.empty());
    CHECK(scene.material_names.empty());
    CHECK(scene.lights.empty());
    CHECK(scene.objects.empty());
}

TEST_CASE("An empty material, light, object and depth cue take OpenGL's defaults", "[scene]") {
    const Scene scene = parse_scene(
        R"({"materials": {"m": {}}, "lights": [{}], "objects": [{"mesh": "sphere"}], "depthCue": {}})", kSource);

    REQUIRE(scene.materials.size() == 1);
    const Material& m = scene.materials[0];
    CHECK(scene.material_names[0] == "m");
    CHECK(same(m.ambient, {0.2f, 0.2f, 0.2f}));
    CHECK(same(m.diffuse, {0.8f, 0.8f, 0.8f}));
    CHECK(same(m.specular, {0, 0, 0}));
    CHECK(same(m.emission, {0, 0, 0}));
    CHECK(m.shininess == 0.0f);

    REQUIRE(scene.lights.size() == 1);
    const Light& l = scene.lights[0];
    CHECK(same(l.ambient, {0, 0, 0}));
    CHECK(same(l.diffuse, {1, 1, 1}));
    CHECK(same(l.specular, {1, 1, 1}));
    CHECK(same(l.position, {0, 0, 1, 0}));
    CHECK(l.is_directional());
    CHECK(same(l.spot_direction, {0, 0, -1}));
    CHECK(l.spot_exponent == 0.0f);
    CHECK(l.spot_cutoff == 180.0f);
    CHECK_FALSE(l.is_spot());
    CHECK(l.constant_attenuation == 1.0f);
    CHECK(l.linear_attenuation == 0.0f);
    CHECK(l.quadratic_attenuation == 0.0f);

    REQUIRE(scene.objects.size() == 1);
    const Object& o = scene.objects[0];
    CHECK(o.mesh == "sphere");
    CHECK(o.mesh_path.empty());
    CHECK(same(o.transform.translate, {0, 0, 0}));
    CHECK(same(o.transform.rotate_degrees, {0, 0, 0}));
    CHECK(same(o.transform.scale, {1, 1, 1}));
    CHECK_FALSE(o.material.has_value());
    CHECK_FALSE(o.color.has_value());
    CHECK(o.color_material == ColorMaterialMode::ambient_and_diffuse);
    CHECK(o.cull == CullFace::back);
    CHECK_FALSE(o.tessellation.has_value());
    CHECK(o.crease_angle_degrees == 180.0f);

    REQUIRE(scene.depth_cue.has_value());
    CHECK(scene.depth_cue->zf == 1.0f);
    CHECK(scene.depth_cue->zb == 0.0f);
    CHECK(scene.depth_cue->sf == 1.0f);
    CHECK(scene.depth_cue->sb == 0.0f);
    CHECK(same(scene.depth_cue->color, {0, 0, 0}));
}

TEST_CASE("The format's example scene parses into the values it states", "[scene]") {
    const std::string example = R"({
      "image":  { "width": 640, "height": 480, "background": [0, 0, 0] },
      "camera": { "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                  "fovy": 45, "near": 0.1, "far": 100 },
      "lightModel": { "ambient": [0.2, 0.2, 0.2], "localViewer": false, "specularModel": "phong" },
      "depthCue": { "zf": 1, "zb": 0, "sf": 1, "sb": 0.1, "color": [0, 0, 0] },
      "materials": { "red": { "diffuse": [0.8, 0.1, 0.1], "specular": [1, 1, 1], "shininess": 64 } },
      "lights": [ { "position": [1, 1, 1, 0] },
                  { "position": [0, 3, 0, 1], "diffuse": [1, 0.9, 0.8], "quadraticAttenuation": 0.1,
                    "spotDirection": [0, -1, 0], "spotCutoff": 30, "spotExponent": 8 } ],
      "objects": [ { "mesh": "sphere", "material": "red",
                     "transform": { "translate": [0, 0, 0], "rotate": [0, 30, 0], "scale": [1, 1, 1] } },
                   { "mesh": "meshes/teapot.obj", "material": { "diffuse": [0.2, 0.5, 0.8] } } ] })";
    const Scene scene = parse_scene(example, kSource);

    CHECK(scene.image.width == 640);
    CHECK(scene.image.height == 480);
    REQUIRE(scene.depth_cue.has_value());
    CHECK(scene.depth_cue->sb == 0.1f);
    CHECK(scene.depth_cue->sf == 1.0f);

    REQUIRE(scene.materials.size() == 2);
    CHECK(scene.material_names == std::vector<std::string>{"red", ""});
    CHECK(same(scene.materials[0].diffuse, {0.8f, 0.1f, 0.1f}));
    CHECK(same(scene.materials[0].specular, {1, 1, 1}));
    CHECK(scene.materials[0].shininess == 64.0f);
    CHECK(same(scene.materials[0].ambient, {0.2f, 0.2f, 0.2f}));  // not given: GL's default
    CHECK(same(scene.materials[1].diffuse, {0.2f, 0.5f, 0.8f}));
    CHECK(same(scene.materials[1].specular, {0, 0, 0}));

    REQUIRE(scene.lights.size() == 2);
    CHECK(same(scene.lights[0].position, {1, 1, 1, 0}));
    CHECK(scene.lights[0].is_directional());
    const Light& spot = scene.lights[1];
    CHECK(same(spot.position, {0, 3, 0, 1}));
    CHECK_FALSE(spot.is_directional());
    CHECK(same(spot.diffuse, {1, 0.9f, 0.8f}));
    CHECK(same(spot.specular, {1, 1, 1}));
    CHECK(spot.quadratic_attenuation == 0.1f);
    CHECK(spot.constant_attenuation == 1.0f);
    CHECK(same(spot.spot_direction, {0, -1, 0}));
    CHECK(spot.spot_cutoff == 30.0f);
    CHECK(spot.is_spot());
    CHECK(spot.spot_exponent == 8.0f);

    REQUIRE(scene.objects.size() == 2);
    CHECK(scene.objects[0].mesh == "sphere");
    CHECK(scene.objects[0].material == 0);
    CHECK(same(scene.objects[0].transform.rotate_degrees, {0, 30, 0}));
    CHECK(scene.objects[1].mesh == "meshes/teapot.obj");
    CHECK(scene.objects[1].mesh_path == (kSceneDir / "meshes/teapot.obj").lexically_normal());
    CHECK(scene.objects[1].material == 1);
}

TEST_CASE("Every object key parses into its field", "[scene]") {
    const Scene scene = parse_scene(R"({"objects": [
        {"mesh": "box", "color": [0.5, 0.25, 1], "colorMaterial": "diffuse", "cull": "none",
         "tessellation": 3, "creaseAngle": 30,
         "transform": {"translate": [1, 2, 3], "rotate": [10, 20, 30], "scale": [2, -1, 0.5]}},
        {"mesh": "plane", "colorMaterial": "ambient", "cull": "front"},
        {"mesh": "sphere", "colorMaterial": "specular", "cull": "back"},
        {"mesh": "sphere", "colorMaterial": "emission"},
        {"mesh": "sphere", "colorMaterial": "ambientAndDiffuse"}]})",
                                    kSource);
    REQUIRE(scene.objects.size() == 5);
    const Object& box = scene.objects[0];
    CHECK(same(*box.color, {0.5f, 0.25f, 1.0f}));
    CHECK(box.color_material == ColorMaterialMode::diffuse);
    CHECK(box.cull == CullFace::none);
    CHECK(box.tessellation == 3);
    CHECK(box.crease_angle_degrees == 30.0f);
    CHECK(same(box.transform.translate, {1, 2, 3}));
    CHECK(same(box.transform.rotate_degrees, {10, 20, 30}));
    CHECK(same(box.transform.scale, {2, -1, 0.5f}));
    CHECK(scene.objects[1].color_material == ColorMaterialMode::ambient);
    CHECK(scene.objects[1].cull == CullFace::front);
    CHECK(scene.objects[2].color_material == ColorMaterialMode::specular);
    CHECK(scene.objects[2].cull == CullFace::back);
    CHECK(scene.objects[3].color_material == ColorMaterialMode::emission);
    CHECK(scene.objects[4].color_material == ColorMaterialMode::ambient_and_diffuse);
}

TEST_CASE("The camera, light model and image keys parse into their fields", "[scene]") {
    const Scene scene = parse_scene(R"({
        "image": {"width": 1920, "height": 1080.0, "background": [0.1, 0.2, 0.3]},
        "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "fovy": 60, "near": 0.5,
                   "far": 50, "ortho": [-2, 2, -1.5, 1.5]},
        "lightModel": {"ambient": [0, 0.1, 0], "localViewer": true, "specularModel": "blinn", "twoSide": false}})",
                                    kSource);
    CHECK(scene.image.width == 1920);
    CHECK(scene.image.height == 1080);
    CHECK(same(scene.image.background, {0.1f, 0.2f, 0.3f}));
    CHECK(same(scene.camera.eye, {1, 2, 3}));
    CHECK(same(scene.camera.target, {0, 1, 0}));
    CHECK(same(scene.camera.up, {0, 0, 1}));
    CHECK(scene.camera.fovy == 60.0f);
    CHECK(scene.camera.near == 0.5f);
    CHECK(scene.camera.far == 50.0f);
    REQUIRE(scene.camera.ortho.has_value());
    CHECK(same(*scene.camera.ortho, {-2, 2, -1.5f, 1.5f}));
    CHECK(same(scene.light_model.ambient, {0, 0.1f, 0}));
    CHECK(scene.light_model.local_viewer);
    CHECK(scene.light_model.specular_model == SpecularModel::blinn);
    CHECK_FALSE(scene.light_model.two_side);
}

TEST_CASE("Named materials come first in file order, inline ones after in object order", "[scene]") {
    const Scene scene = parse_scene(R"({
        "materials": {"zeta": {"shininess": 1}, "alpha": {"shininess": 2}},
        "objects": [{"mesh": "sphere", "material": {"shininess": 3}},
                    {"mesh": "sphere", "material": "alpha"},
                    {"mesh": "sphere", "material": {"shininess": 4}},
                    {"mesh": "sphere", "material": "zeta"}]})",
                                    kSource);
    CHECK(scene.material_names == std::vector<std::string>{"zeta", "alpha", "", ""});
    REQUIRE(scene.materials.size() == 4);
    CHECK(scene.materials[0].shininess == 1.0f);
    CHECK(scene.materials[1].shininess == 2.0f);
    CHECK(scene.materials[2].shininess == 3.0f);
    CHECK(scene.materials[3].shininess == 4.0f);
    CHECK(scene.objects[0].material == 2);
    CHECK(scene.objects[1].material == 1);
    CHECK(scene.objects[2].material == 3);
    CHECK(scene.objects[3].material == 0);
}

TEST_CASE("Values on the edges of OpenGL's ranges are accepted", "[scene]") {
    const Scene scene = parse_scene(R"({
        "materials": {"m": {"shininess": 1000}, "n": {"shininess": 0, "emission": [5, 0, 0]}},
        "lights": [{"spotCutoff": 90, "spotExponent": 128}, {"spotCutoff": 0, "spotExponent": 0},
                   {"spotCutoff": 180}, {"constantAttenuation": 0, "linearAttenuation": 0.5},
                   {"diffuse": [3, 3, 3]}],
        "image": {"width": 16384, "height": 1},
        "depthCue": {"zf": 0, "zb": 1, "sf": 0.5, "sb": 0.5}})",
                                    kSource);
    CHECK(scene.materials[0].shininess == kMaxShininess);
    CHECK(same(scene.materials[1].emission, {5, 0, 0}));  // colors are not capped
    CHECK(scene.lights[0].spot_cutoff == 90.0f);
    CHECK(scene.lights[0].spot_exponent == 128.0f);
    CHECK(scene.lights[1].spot_cutoff == 0.0f);
    CHECK_FALSE(scene.lights[2].is_spot());
    CHECK(scene.lights[3].constant_attenuation == 0.0f);
    CHECK(scene.lights[3].linear_attenuation == 0.5f);
    CHECK(same(scene.lights[4].diffuse, {3, 3, 3}));
    CHECK(scene.image.width == 16384);
}

TEST_CASE("Each validation rule rejects its bad value and names the key", "[scene]") {
    const std::vector<RejectCase> cases = {
        // lights
        {"spotExponent above 128", R"({"lights":[{"spotExponent":129}]})", "lights[0].spotExponent", "[0, 128]"},
        {"spotExponent below 0", R"({"lights":[{},{"spotExponent":-1}]})", "lights[1].spotExponent", "[0, 128]"},
        {"spotCutoff between 90 and 180", R"({"lights":[{"spotCutoff":95}]})", "lights[0].spotCutoff", "exactly 180"},
        {"spotCutoff just below 180", R"({"lights":[{"spotCutoff":179.9}]})", "lights[0].spotCutoff", "exactly 180"},
        {"spotCutoff below 0", R"({"lights":[{"spotCutoff":-5}]})", "lights[0].spotCutoff", "[0, 90]"},
        {"negative constant attenuation", R"({"lights":[{"constantAttenuation":-1}]})",
         "lights[0].constantAttenuation", "≥ 0"},
        {"negative linear attenuation", R"({"lights":[{"linearAttenuation":-0.5}]})", "lights[0].linearAttenuation",
         "≥ 0"},
        {"negative quadratic attenuation", R"({"lights":[{"quadraticAttenuation":-0.1}]})",
         "lights[0].quadraticAttenuation", "≥ 0"},
        {"attenuation all zero", R"({"lights":[{"constantAttenuation":0}]})", "lights[0].constantAttenuation",
         "not all be zero"},
        {"position w neither 0 nor 1", R"({"lights":[{"position":[0,1,0,0.5]}]})", "lights[0].position[3]",
         "0 (directional) or 1"},
        {"directional light without direction", R"({"lights":[{"position":[0,0,0,0]}]})", "lights[0].position",
         "non-zero direction"},
        {"position of 3 numbers", R"({"lights":[{"position":[0,1,0]}]})", "lights[0].position",
         "array of 4 numbers"},
        {"zero spot direction", R"({"lights":[{"spotDirection":[0,0,0]}]})", "lights[0].spotDirection", "zero"},
        {"negative light color", R"({"lights":[{"specular":[1,1,-0.5]}]})", "lights[0].specular[2]", "≥ 0"},
        {"lights not an array", R"({"lights":{"position":[0,0,1,0]}})", "lights", "must be an array, got object"},
        // materials
        {"shininess below 0", R"({"materials":{"red":{"shininess":-1}}})", "materials.red.shininess", "[0, 1000]"},
        {"shininess above the limit", R"({"materials":{"red":{"shininess":1001}}})", "materials.red.shininess",
         "[0, 1000]"},
        {"inline shininess above the limit", R"({"objects":[{"mesh":"sphere","material":{"shininess":5000}}]})",
         "objects[0].material.shininess", "[0, 1000]"},
        {"negative material color", R"({"materials":{"red":{"diffuse":[0.8,-0.1,0.1]}}})", "materials.red.diffuse[1]",
         "≥ 0"},
        {"empty material name", R"({"materials":{"":{}}})", "materials", "must not be empty"},
        {"unknown material name", R"({"materials":{"blue":{}},"objects":[{"mesh":"sphere","material":"blu"}]})",
         "objects[0].material", "unknown material \"blu\" (did you mean blue?)"},
        {"material of the wrong type", R"({"objects":[{"mesh":"sphere","material":5}]})", "objects[0].material",
         "material name or a material object, got number"},
        // numbers and vectors
        {"number beyond a float", R"({"camera":{"fovy":1e39}})", "camera.fovy", "fits a float"},
        {"vector too short", R"({"camera":{"eye":[0,0]}})", "camera.eye", "array of 3 numbers, got an array of 2"},
        {"vector too long", R"({"image":{"background":[0,0,0,1]}})", "image.background", "array of 3 numbers"},
        {"string in a vector", R"({"camera":{"eye":[0,"1",5]}})", "camera.eye[1]", "must be a number, got string"},
        // image
        {"width zero", R"({"image":{"width":0}})", "image.width", "[1, 16384]"},
        {"width beyond the maximum", R"({"image":{"width":16385}})", "image.width", "[1, 16384]"},
        {"height negative", R"({"image":{"height":-1}})", "image.height", "[1, 16384]"},
        {"width not whole", R"({"image":{"width":640.5}})", "image.width", "whole number"},
        {"negative background", R"({"image":{"background":[-1,0,0]}})", "image.background[0]", "≥ 0"},
        // camera
        {"near zero", R"({"camera":{"near":0}})", "camera.near", "> 0"},
        {"far below near", R"({"camera":{"near":1,"far":0.5}})", "camera.far", "greater than near"},
        {"far equal to near", R"({"camera":{"near":1,"far":1}})", "camera.far", "greater than near"},
        {"near beyond the default far", R"({"camera":{"near":200}})", "camera.near", "greater than near"},
        {"fovy zero", R"({"camera":{"fovy":0}})", "camera.fovy", "(0, 180)"},
        {"fovy 180", R"({"camera":{"fovy":180}})", "camera.fovy", "(0, 180)"},
        {"ortho left equals right", R"({"camera":{"ortho":[1,1,-1,1]}})", "camera.ortho", "left and right"},
        {"ortho bottom equals top", R"({"camera":{"ortho":[-1,1,2,2]}})", "camera.ortho", "bottom and top"},
        {"ortho of 3 numbers", R"({"camera":{"ortho":[-1,1,2]}})", "camera.ortho", "array of 4 numbers"},
        {"eye equals target", R"({"camera":{"eye":[1,2,3],"target":[1,2,3]}})", "camera.target", "must differ"},
        {"up parallel to the view", R"({"camera":{"eye":[0,5,0],"target":[0,0,0]}})", "camera.up", "parallel"},
        {"up zero", R"({"camera":{"up":[0,0,0]}})", "camera.up", "zero vector"},
        // light model
        {"unknown specular model", R"({"lightModel":{"specularModel":"gouraud"}})", "lightModel.specularModel",
         "one of \"phong\", \"blinn\""},
        {"localViewer not a boolean", R"({"lightModel":{"localViewer":1}})", "lightModel.localViewer",
         "true or false, got number"},
        {"negative global ambient", R"({"lightModel":{"ambient":[0.2,-0.2,0.2]}})", "lightModel.ambient[1]", "≥ 0"},
        // depth cue
        {"zf equals zb", R"({"depthCue":{"zf":0.5,"zb":0.5}})", "depthCue.zb", "must differ"},
        {"sf above 1", R"({"depthCue":{"sf":1.5}})", "depthCue.sf", "[0, 1]"},
        {"sb below 0", R"({"depthCue":{"sb":-0.1}})", "depthCue.sb", "[0, 1]"},
        {"sb above sf", R"({"depthCue":{"sf":0.3,"sb":0.6}})", "depthCue.sb", "must not exceed sf"},
        {"negative atmosphere color", R"({"depthCue":{"color":[0,0,-1]}})", "depthCue.color[2]", "≥ 0"},
        // objects
        {"object without mesh", R"({"objects":[{"material":{}}]})", "objects[0].mesh", "needs a mesh"},
        {"mesh of the wrong type", R"({"objects":[{"mesh":3}]})", "objects[0].mesh", "must be a string"},
        {"mesh file missing", R"({"objects":[{"mesh":"sphere"},{"mesh":"meshes/nothing.obj"}]})", "objects[1].mesh",
         "not found"},
        {"misspelt primitive", R"({"objects":[{"mesh":"Sphere"}]})", "objects[0].mesh", "did you mean the primitive sphere?"},
        {"unknown color material", R"({"objects":[{"mesh":"box","colorMaterial":"specularAndDiffuse"}]})",
         "objects[0].colorMaterial", "must be one of"},
        {"unknown cull", R"({"objects":[{"mesh":"box","cull":"both"}]})", "objects[0].cull", "must be one of"},
        {"negative object color", R"({"objects":[{"mesh":"box","color":[-1,0,0]}]})", "objects[0].color[0]", "≥ 0"},
        {"tessellation of an OBJ", R"({"objects":[{"mesh":"meshes/teapot.obj","tessellation":2}]})",
         "objects[0].tessellation", "only to the primitives"},
        {"tessellation too fine", R"({"objects":[{"mesh":"sphere","tessellation":1025}]})", "objects[0].tessellation",
         "[1, 1024]"},
        {"tessellation zero", R"({"objects":[{"mesh":"box","tessellation":0}]})", "objects[0].tessellation",
         "[1, 1024]"},
        {"tessellation not whole", R"({"objects":[{"mesh":"sphere","tessellation":2.5}]})", "objects[0].tessellation",
         "whole number"},
        {"crease angle above 180", R"({"objects":[{"mesh":"sphere","creaseAngle":200}]})", "objects[0].creaseAngle",
         "[0, 180]"},
        {"zero scale", R"({"objects":[{"mesh":"sphere","transform":{"scale":[1,0,1]}}]})",
         "objects[0].transform.scale[1]", "must not be 0"},
        {"objects not an array", R"({"objects":"sphere"})", "objects", "must be an array, got string"},
        // keys and types
        {"unknown light key", R"({"lights":[{},{},{},{"spotCutof":30}]})", "lights[3].spotCutof",
         "unknown key (did you mean spotCutoff?)"},
        {"unknown top-level key", R"({"camra":{}})", "camra", "unknown key (did you mean camera?)"},
        {"unknown key far from any", R"({"camera":{"zoom":2}})", "camera.zoom", "unknown key"},
        {"unknown transform key", R"({"objects":[{"mesh":"box","transform":{"rotation":[0,0,0]}}]})",
         "objects[0].transform.rotation", "did you mean rotate?"},
        {"number given as a string", R"({"camera":{"fovy":"45"}})", "camera.fovy", "must be a number, got string"},
        {"section of the wrong type", R"({"camera":[0,0,5]})", "camera", "must be an object, got array"},
        {"boolean for a number", R"({"lights":[{"spotExponent":true}]})", "lights[0].spotExponent",
         "must be a number, got boolean"},
        {"null for a vector", R"({"camera":{"eye":null}})", "camera.eye", "got null"},
        {"root not an object", "[1, 2]", "", "must be an object, got array"},
    };
    for (const auto& c : cases) {
        DYNAMIC_SECTION(c.rule) {
            const InputError error = error_of(c.json);
            CHECK(error.file() == kSource.string());
            CHECK(error.where() == c.where);
            CHECK_THAT(error.reason(), Catch::Contains(c.reason));
            // One line naming all three, as the user sees it.
            CHECK_THAT(std::string(error.what()), Catch::StartsWith(kSource.string()) && Catch::Contains(c.reason));
        }
    }
}

TEST_CASE("A JSON syntax error names the file, line and column", "[scene]") {
    // The trailing comma makes the '}' on line 4, column 3 unexpected.
    const InputError error = error_of("{\n  \"image\": {\n    \"width\": 640,\n  }\n}");
    CHECK(error.file() == kSource.string());
    CHECK(error.where() == "line 4, column 3");
    CHECK_THAT(error.reason(), Catch::StartsWith("invalid JSON: syntax error") && !Catch::Contains("json.exception"));

    const InputError truncated = error_of("{\n  \"camera\": {\"fovy\": 45}");
    CHECK(truncated.where() == "line 2, column 25");  // just past the last character
    CHECK_THAT(truncated.reason(), Catch::Contains("end of input"));

    const InputError empty = error_of("");
    CHECK(empty.where() == "line 1, column 1");
}

TEST_CASE("A number too large for a double names its key and line", "[scene]") {
    const InputError error = error_of("{\n\n  \"camera\": {\"far\": 1e400}}");
    CHECK(error.where() == "camera.far");
    CHECK_THAT(error.reason(), Catch::Contains("got 1e400") && Catch::Contains("(line 3, column 21)"));
}

TEST_CASE("load_scene reads a file and resolves meshes next to it", "[scene]") {
    TempFolder folder;
    folder.write("models/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    folder.write("scene.json", R"({"objects": [{"mesh": "models/tri.obj"}, {"mesh": "plane"}]})");
    const Scene scene = load_scene(folder.path / "scene.json");
    CHECK(scene.source == folder.path / "scene.json");
    REQUIRE(scene.objects.size() == 2);
    CHECK(scene.objects[0].mesh == "models/tri.obj");
    CHECK(scene.objects[0].mesh_path == folder.path / "models/tri.obj");
    CHECK(scene.objects[1].mesh_path.empty());

    // An absolute path is taken as it is.
    const std::string absolute = (folder.path / "models/tri.obj").string();
    const Scene from_elsewhere = parse_scene(R"({"objects": [{"mesh": ")" + absolute + "\"}]}", "/nowhere/x.json");
    CHECK(from_elsewhere.objects[0].mesh_path == absolute);
}

TEST_CASE("load_scene names a missing scene file", "[scene]") {
    TempFolder folder;
    const auto missing = folder.path / "absent.json";
    try {
        load_scene(missing);
        FAIL("no error for a missing scene file");
    } catch (const InputError& e) {
        CHECK(e.file() == missing.string());
        CHECK_THAT(e.reason(), Catch::Contains("no such scene file"));
    }
}
