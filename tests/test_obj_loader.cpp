// Stage 1, the scene: OBJ meshes and their MTL materials load into a Mesh, bad lines are named.
#include "scene/obj_loader.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <glm/geometric.hpp>

#include <map>
#include <set>
#include <utility>

using namespace phongcl;
using phongcl::testing::TempFolder;

namespace {

const std::filesystem::path kMeshDir = std::filesystem::path(PHONGCL_SCENE_DIR) / "meshes";

glm::vec3 face_normal(const Mesh& mesh, std::size_t t) {
    const glm::uvec3 tri = mesh.triangles[t];
    return glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x], mesh.positions[tri.z] - mesh.positions[tri.x]);
}

// The InputError that loading `text` as an OBJ throws; fails the test when it throws none.
InputError obj_error(const TempFolder& folder, const std::string& text) {
    const auto file = folder.write("bad.obj", text);
    try {
        load_obj(file);
    } catch (const InputError& e) {
        CHECK(e.file() == file.string());
        return e;
    }
    FAIL("no InputError for: " << text);
    throw std::logic_error("unreachable");
}

// Directed edges that have no twin running the other way: zero for a closed, consistently
// wound mesh whose shared positions are shared vertices.
std::size_t unmatched_edges(const Mesh& mesh) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& t : mesh.triangles) {
        edges.insert({t.x, t.y});
        edges.insert({t.y, t.z});
        edges.insert({t.z, t.x});
    }
    std::size_t unmatched = 0;
    for (const auto& [a, b] : edges) unmatched += edges.count({b, a}) == 0 ? 1 : 0;
    return unmatched;
}

}  // namespace

TEST_CASE("An OBJ quad and triangle load as three triangles with their winding", "[obj]") {
    TempFolder folder;
    const auto file = folder.write("quad.obj",
                                   "# a unit square and a triangle beside it, both facing +z\n"
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
                                   "f 1 2 3 4\n"
                                   "f 2 5 3\n");
    const Mesh mesh = load_obj(file);
    REQUIRE(mesh.positions.size() == 5);
    REQUIRE(mesh.triangles.size() == 3);
    CHECK(mesh.normals.empty());
    CHECK(mesh.materials.empty());
    CHECK(mesh.triangle_material.empty());
    // The quad's fan from its first corner: (1,2,3) and (1,3,4).
    const auto at = [&](std::size_t t, int corner) { return mesh.positions[mesh.triangles[t][corner]]; };
    CHECK(at(0, 0) == glm::vec3(0, 0, 0));
    CHECK(at(0, 1) == glm::vec3(1, 0, 0));
    CHECK(at(0, 2) == glm::vec3(1, 1, 0));
    CHECK(at(1, 0) == glm::vec3(0, 0, 0));
    CHECK(at(1, 1) == glm::vec3(1, 1, 0));
    CHECK(at(1, 2) == glm::vec3(0, 1, 0));
    CHECK(at(2, 0) == glm::vec3(1, 0, 0));
    CHECK(at(2, 1) == glm::vec3(2, 0, 0));
    CHECK(at(2, 2) == glm::vec3(1, 1, 0));
    // Counter-clockwise seen from +z: every cross product points at +z, with twice the area.
    CHECK(face_normal(mesh, 0) == glm::vec3(0, 0, 1));
    CHECK(face_normal(mesh, 1) == glm::vec3(0, 0, 1));
    CHECK(face_normal(mesh, 2) == glm::vec3(0, 0, 1));
    // The corners the faces share are one vertex each.
    CHECK(mesh.triangles[0].x == mesh.triangles[1].x);
    CHECK(mesh.triangles[0].z == mesh.triangles[1].y);
    CHECK(mesh.triangles[0].y == mesh.triangles[2].x);
    CHECK(mesh.triangles[0].z == mesh.triangles[2].z);
}

TEST_CASE("An OBJ pentagon becomes a fan of three triangles around its first corner", "[obj]") {
    TempFolder folder;
    const auto file = folder.write("pentagon.obj", "v 0 0 0\nv 2 0 0\nv 3 2 0\nv 1 3 0\nv -1 2 0\nf 1 2 3 4 5\n");
    const Mesh mesh = load_obj(file);
    REQUIRE(mesh.triangles.size() == 3);
    for (std::size_t t = 0; t < 3; ++t) {
        CHECK(mesh.positions[mesh.triangles[t].x] == glm::vec3(0, 0, 0));
        CHECK(face_normal(mesh, t).z > 0.0f);
    }
    CHECK(mesh.triangles[0].z == mesh.triangles[1].y);
    CHECK(mesh.triangles[1].z == mesh.triangles[2].y);
}

TEST_CASE("OBJ corners at equal positions share one vertex, whatever their index", "[obj]") {
    TempFolder folder;
    // Vertices 3 and 4 repeat vertices 2 and 1 (one as -0), as patch seams in the teapot do;
    // the negative indices count back from the last vertex read.
    const auto file = folder.write("seam.obj",
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                   "v 0 1 0\nv -0 0 0\nv -1 0 0\n"
                                   "f 1 2 3\n"
                                   "f -2 -3 -1\n");
    const Mesh mesh = load_obj(file);
    REQUIRE(mesh.triangles.size() == 2);
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.triangles[1].x == mesh.triangles[0].x);  // (-0,0,0) is (0,0,0)
    CHECK(mesh.triangles[1].y == mesh.triangles[0].z);  // the repeated (0,1,0)
    CHECK(mesh.positions[mesh.triangles[1].z] == glm::vec3(-1, 0, 0));
    CHECK(face_normal(mesh, 1).z > 0.0f);
}

TEST_CASE("OBJ vertex normals are kept, one vertex per position and normal pair", "[obj]") {
    TempFolder folder;
    // Two faces of a cube meeting at the edge x = 1, z = 0..1, each with its own flat normal.
    const auto file = folder.write("edge.obj",
                                   "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 1 0 0\nv 1 1 0\n"
                                   "vn 0 0 1\nvn 1 0 0\n"
                                   "f 1//1 2//1 3//1\n"
                                   "f 2//2 4//2 5//2 3//2\n");
    const Mesh mesh = load_obj(file);
    REQUIRE(mesh.triangles.size() == 3);
    REQUIRE(mesh.normals.size() == mesh.positions.size());
    // Positions 2 and 3 carry both normals, so they split: 3 + 4 vertices.
    CHECK(mesh.positions.size() == 7);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const glm::vec3 expected = t == 0 ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0);
        for (int corner = 0; corner < 3; ++corner) CHECK(mesh.normals[mesh.triangles[t][corner]] == expected);
        CHECK(glm::dot(glm::normalize(face_normal(mesh, t)), expected) == Approx(1.0f));
    }
}

TEST_CASE("An OBJ with normals on only some corners leaves every normal to the geometry stage", "[obj]") {
    TempFolder folder;
    const auto file = folder.write("mixed.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
                                                "f 1//1 2//1 3//1\nf 2 4 3\n");
    const Mesh mesh = load_obj(file);
    CHECK(mesh.triangles.size() == 2);
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.normals.empty());
}

TEST_CASE("MTL colors and shininess map onto the material, one index per triangle", "[obj]") {
    TempFolder folder;
    folder.write("colors.mtl",
                 "newmtl shiny\n"
                 "Ka 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.8 0.9\nNs 96\nKe 0.01 0.02 0.03\n"
                 "newmtl glaring\n"
                 "Kd 1 0 0\nNs 5000\n");
    const auto file = folder.write("colored.obj",
                                   "mtllib colors.mtl\n"
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                   "f 1 2 3\n"          // before any usemtl
                                   "usemtl glaring\n"
                                   "f 1 3 4\n"
                                   "usemtl shiny\n"
                                   "f 1 2 3 4\n");
    const Mesh mesh = load_obj(file);
    REQUIRE(mesh.triangles.size() == 4);
    // The MTL's two, then GL's default for the face before any usemtl.
    REQUIRE(mesh.materials.size() == 3);
    CHECK(mesh.material_names == std::vector<std::string>{"shiny", "glaring", ""});
    const Material& shiny = mesh.materials[0];
    CHECK(shiny.ambient == glm::vec3(0.1f, 0.2f, 0.3f));
    CHECK(shiny.diffuse == glm::vec3(0.4f, 0.5f, 0.6f));
    CHECK(shiny.specular == glm::vec3(0.7f, 0.8f, 0.9f));
    CHECK(shiny.emission == glm::vec3(0.01f, 0.02f, 0.03f));
    CHECK(shiny.shininess == 96.0f);
    const Material& glaring = mesh.materials[1];
    CHECK(glaring.diffuse == glm::vec3(1, 0, 0));
    CHECK(glaring.ambient == glm::vec3(0, 0, 0));  // absent from the MTL: 0
    CHECK(glaring.shininess == kMaxShininess);     // 5000 clamped
    const Material& fallback = mesh.materials[2];
    CHECK(fallback.ambient == glm::vec3(0.2f, 0.2f, 0.2f));
    CHECK(fallback.diffuse == glm::vec3(0.8f, 0.8f, 0.8f));
    CHECK(mesh.triangle_material == std::vector<std::uint32_t>{2, 1, 0, 0});
}

TEST_CASE("An OBJ whose faces use no material has no materials of its own", "[obj]") {
    TempFolder folder;
    folder.write("unused.mtl", "newmtl idle\nKd 1 1 1\n");
    const auto file = folder.write("plain.obj", "mtllib unused.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Mesh mesh = load_obj(file);
    CHECK(mesh.triangles.size() == 1);
    CHECK(mesh.materials.empty());
    CHECK(mesh.material_names.empty());
    CHECK(mesh.triangle_material.empty());
}

TEST_CASE("A missing OBJ file is named", "[obj]") {
    TempFolder folder;
    const auto missing = folder.path / "absent.obj";
    try {
        load_obj(missing);
        FAIL("no error for a missing mesh file");
    } catch (const InputError& e) {
        CHECK(e.file() == missing.string());
        CHECK(e.where().empty());
        CHECK_THAT(e.reason(), Catch::Contains("no such mesh file"));
    }
}

TEST_CASE("A malformed OBJ line is named by its number", "[obj]") {
    struct BadLine {
        const char* problem;
        std::string obj;
        std::string where;
        std::string reason;
    };
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";  // lines 1-3
    const std::vector<BadLine> cases = {
        {"a word for an index", triangle + "# comment\nf 1 2 abc\n", "line 5", "\"abc\" is not a vertex index"},
        {"an index past the last vertex", triangle + "f 1 2 3\nf 1 2 4\n", "line 5", "vertex index 4 is out of range"},
        {"a negative index before the first vertex", triangle + "f -1 -2 -4\n", "line 4", "out of range"},
        {"index zero", triangle + "f 0 1 2\n", "line 4", "vertex index 0 is out of range"},
        {"a vertex of two numbers", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", "line 2", "needs x y z, got 2 values"},
        {"a vertex with a word", "v 0 0 0\nv 1 zero 0\n", "line 2", "\"zero\" is not a finite number"},
        {"a vertex of infinity", "v 0 0 inf\n", "line 1", "not a finite number"},
        {"a normal of two numbers", triangle + "vn 0 1\n", "line 4", "needs x y z"},
        {"a face of two corners", triangle + "f 1 2\n", "line 4", "at least 3 corners"},
        {"a normal index with no normals", triangle + "f 1//1 2//1 3//1\n", "line 4", "normal index 1 is out of range"},
        {"a texture index with no texture coordinates", triangle + "f 1/1 2/1 3/1\n", "line 4",
         "texture coordinate index 1 is out of range"},
        {"a corner with too many slashes", triangle + "f 1/1/1/1 2 3\n", "line 4", "is not a face corner"},
        {"a missing material library", "mtllib nowhere.mtl\n" + triangle, "line 1", "material library not found"},
        {"an unknown material", triangle + "usemtl ghost\nf 1 2 3\n", "line 4", "usemtl names \"ghost\""},
    };
    for (const auto& c : cases) {
        DYNAMIC_SECTION(c.problem) {
            TempFolder folder;
            const InputError error = obj_error(folder, c.obj);
            CHECK(error.where() == c.where);
            CHECK_THAT(error.reason(), Catch::Contains(c.reason));
        }
    }
}

// The InputError that loading `obj` (beside `mtl`, as bad.mtl) throws: it names the MTL file.
InputError mtl_error(const std::string& mtl, const std::string& obj) {
    TempFolder folder;
    const auto mtl_file = folder.write("bad.mtl", mtl);
    const auto obj_file = folder.write("bad.obj", obj);
    try {
        load_obj(obj_file);
    } catch (const InputError& e) {
        CHECK(e.file() == mtl_file.string());
        return e;
    }
    FAIL("no InputError for the MTL file: " << mtl);
    throw std::logic_error("unreachable");
}

const std::string kUsesDark = "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl dark\nf 1 2 3\n";

TEST_CASE("A negative MTL color is rejected, naming the MTL file and the material", "[obj]") {
    const InputError error = mtl_error("newmtl dark\nKd 0.5 -0.5 0.5\n", kUsesDark);
    CHECK(error.where() == "material \"dark\"");
    CHECK_THAT(error.reason(), Catch::Contains("Kd"));
}

TEST_CASE("An MTL color or shininess that is not a finite number is refused with its line", "[obj][robust]") {
    // Read as 0 before, silently.
    const InputError nan_kd = mtl_error("newmtl dark\n\nKd nan 0.5 0.5\n", kUsesDark);
    CHECK(nan_kd.where() == "line 3");
    CHECK_THAT(nan_kd.reason(), Catch::Contains("Kd: \"nan\" is not a finite number"));
    const InputError word = mtl_error("newmtl dark\nNs shiny\n", kUsesDark);
    CHECK(word.where() == "line 2");
    CHECK_THAT(word.reason(), Catch::Contains("Ns: \"shiny\""));
    const InputError huge = mtl_error("newmtl dark\nKs 1 1 1e39\n", kUsesDark);
    CHECK(huge.where() == "line 2");
    const InputError two = mtl_error("newmtl dark\nKa 1 1\n", kUsesDark);
    CHECK_THAT(two.reason(), Catch::Contains("Ka needs r g b"));
}

TEST_CASE("An MTL grey given as one number applies to all three channels", "[obj][robust]") {
    TempFolder folder;
    folder.write("grey.mtl", "newmtl grey\nKd 0.25\n");
    const Mesh mesh = load_obj(folder.write("grey.obj", "mtllib grey.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl grey\nf 1 2 3\n"));
    REQUIRE(mesh.materials.size() == 1);
    CHECK(mesh.materials[0].diffuse == glm::vec3(0.25f));
    CHECK(mesh.materials[0].shininess == 1.0f);  // absent: 1, as MTL readers default it
}

TEST_CASE("The repository's meshes load with every face as a triangle", "[obj]") {
    struct Expected {
        const char* file;
        std::size_t triangles;
        std::size_t vertices;        // the ones faces use, equal positions merged
        std::size_t unmatched_edges;  // boundary edges: 0 for a closed mesh
    };
    // Counts from the files (see scenes/meshes/SOURCES.md). The teapot repeats 403 of its
    // 3644 vertices along its patch seams and is not closed; the bunny's faces use 34834 of
    // its 35947 vertices, and it has holes in its base.
    const Expected meshes[] = {{"teapot.obj", 6320, 3241, 160},
                               {"stanford-bunny.obj", 69451, 34834, 223},
                               {"spot.obj", 5856, 2930, 0},
                               {"fandisk.obj", 12946, 6475, 0}};
    for (const auto& expected : meshes) {
        DYNAMIC_SECTION(expected.file) {
            const Mesh mesh = load_obj(kMeshDir / expected.file);
            CHECK(mesh.triangles.size() == expected.triangles);
            CHECK(mesh.positions.size() == expected.vertices);
            CHECK(mesh.normals.empty());
            CHECK(mesh.materials.empty());
            CHECK(unmatched_edges(mesh) == expected.unmatched_edges);
            std::size_t degenerate = 0;
            for (const auto& t : mesh.triangles) {
                REQUIRE(std::max({t.x, t.y, t.z}) < mesh.positions.size());
                degenerate += (t.x == t.y || t.y == t.z || t.z == t.x) ? 1 : 0;
            }
            CHECK(degenerate == 0);
            // A closed mesh wound counter-clockwise from outside encloses a positive volume.
            if (expected.unmatched_edges == 0) {
                double volume = 0.0;
                for (const auto& t : mesh.triangles)
                    volume += glm::dot(glm::dvec3(mesh.positions[t.x]),
                                       glm::cross(glm::dvec3(mesh.positions[t.y]), glm::dvec3(mesh.positions[t.z])));
                CHECK(volume > 0.0);
            }
        }
    }
}
