// Stage 1, the scene: hostile OBJ files. Every index is checked against what the one parser
// read, line and word boundaries are the parser's own, and files that are not text OBJ meshes
// are refused with what was found instead.
#include "scene/obj_loader.h"
#include "temp_folder.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <sys/stat.h>

using namespace phongcl;
using phongcl::testing::TempFolder;

namespace {

// The InputError loading `text` throws; fails the test when it throws none.
InputError obj_error(const std::string& text) {
    TempFolder folder;
    const auto file = folder.write("hostile.obj", text);
    try {
        load_obj(file);
    } catch (const InputError& e) {
        CHECK(e.file() == file.string());
        return e;
    }
    FAIL("no InputError for an OBJ of " << text.size() << " bytes");
    throw std::logic_error("unreachable");
}

Mesh load_text(const std::string& text) {
    TempFolder folder;
    return load_obj(folder.write("mesh.obj", text));
}

}  // namespace

TEST_CASE("A vertical tab separates the words of an OBJ line, for every statement", "[obj][robust]") {
    // Before, the check read `v\v-1 -1 0` as one vertex and the parser as none, so
    // `f 1 2 3` indexed an empty array.
    const Mesh mesh = load_text("v\v-1 -1 0\nv\v1 -1 0\nv\v0 1 0\nf\v1 2 3\n");
    REQUIRE(mesh.triangles.size() == 1);
    REQUIRE(mesh.positions.size() == 3);
    CHECK(mesh.positions[mesh.triangles[0].x] == glm::vec3(-1, -1, 0));
    CHECK(mesh.positions[mesh.triangles[0].y] == glm::vec3(1, -1, 0));
    CHECK(mesh.positions[mesh.triangles[0].z] == glm::vec3(0, 1, 0));
}

TEST_CASE("A lone CR ends an OBJ line, so an index behind it is checked", "[obj][robust]") {
    const InputError error = obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n# note\rf 1 2 99999\n");
    CHECK(error.where() == "line 5");
    CHECK_THAT(error.reason(), Catch::Contains("vertex index 99999 is out of range: 3 vertices"));

    const Mesh mesh = load_text("v 0 0 0\rv 1 0 0\rv 0 1 0\rv 1 1 0\rf 1 2 3\rf 2 4 3\r");
    CHECK(mesh.positions.size() == 4);
    CHECK(mesh.triangles.size() == 2);
    // CR LF is one line end, not two: the error names the right line.
    CHECK(obj_error("v 0 0 0\r\nv 1 0 0\r\nf 1 2 3\r\n").where() == "line 3");
}

TEST_CASE("A normal statement without numbers is refused, not skipped", "[obj][robust]") {
    const InputError error = obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn\v\nf 1//1 2//1 3//1\n");
    CHECK(error.where() == "line 4");
    CHECK_THAT(error.reason(), Catch::Contains("a normal (vn) needs x y z, got 0 values"));
}

TEST_CASE("A polygon with 300 corners keeps all of them in its fan", "[obj][robust]") {
    // tinyobjloader stored the corner count in one byte: 300 became 44.
    std::string text;
    const int corners = 300;
    for (int i = 0; i < corners; ++i) {
        const double angle = 2.0 * 3.141592653589793 * i / corners;
        text += "v " + std::to_string(std::cos(angle)) + " " + std::to_string(std::sin(angle)) + " 0\n";
    }
    text += "f";
    for (int i = 1; i <= corners; ++i) text += " " + std::to_string(i);
    text += "\n";
    const Mesh mesh = load_text(text);
    REQUIRE(mesh.triangles.size() == std::size_t(corners - 2));
    std::set<std::uint32_t> used;
    for (const auto& t : mesh.triangles) {
        CHECK(t.x == mesh.triangles[0].x);  // every triangle fans from the first corner
        used.insert({t.x, t.y, t.z});
        CHECK(glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]).z > 0);
    }
    CHECK(used.size() == std::size_t(corners));
    // A bad corner far along the line is still named.
    CHECK_THAT(obj_error(text.substr(0, text.size() - 1) + " 301\n").reason(),
               Catch::Contains("vertex index 301 is out of range"));
}

TEST_CASE("Files that hold no faces are refused with what they hold", "[obj][robust]") {
    for (const std::string& text : {std::string(), std::string("# only a comment\n# and another\n"),
                                    std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n")}) {
        const InputError error = obj_error(text);
        CHECK(error.where().empty());
        CHECK_THAT(error.reason(), Catch::StartsWith("no faces"));
    }
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\n").reason(), Catch::Contains("2 vertices"));
    // Text that is not an OBJ file at all: its lines are no statements.
    CHECK_THAT(obj_error("root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/usr/sbin:/usr/sbin/nologin\n").reason(),
               Catch::StartsWith("no faces"));
}

TEST_CASE("Binary and UTF-16 files are not read as OBJ text", "[obj][robust]") {
    const std::string utf16("\xff\xfe" "v\0 \0" "0\0", 8);
    CHECK_THAT(obj_error(utf16).reason(), Catch::Contains("not a text OBJ file: found a UTF-16 byte order mark"));
    const std::string utf16_no_bom("v\0 \0" "0\0", 6);
    CHECK_THAT(obj_error(utf16_no_bom).reason(), Catch::Contains("not a text OBJ file: found the control byte 0x00"));
    const std::string binary = "v 0 0 0\n\x89PNG\x1a\x02\x7f";
    const InputError error = obj_error(binary);
    CHECK(error.where() == "line 2");
    CHECK_THAT(error.reason(), Catch::Contains("found the control byte 0x1a"));
    // A UTF-8 byte order mark and UTF-8 names are text.
    CHECK(load_text("\xef\xbb\xbfo caf\xc3\xa9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").triangles.size() == 1);
}

TEST_CASE("A vertex coordinate beyond a float's range is refused, not dropped", "[obj][robust]") {
    const InputError error = obj_error("v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK(error.where() == "line 2");
    CHECK_THAT(error.reason(), Catch::Contains("\"1e39\" is not a finite number that fits a float"));
    CHECK_THAT(obj_error("v 0 0 0\nv nan 0 0\n").reason(), Catch::Contains("\"nan\""));
    CHECK_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n").reason(),
               Catch::Contains("out of range"));
}

TEST_CASE("A directory, a FIFO or a device given as a mesh is named as what it is", "[obj][robust]") {
    TempFolder folder;
    const auto refuse = [](const std::filesystem::path& path) {
        try {
            load_obj(path);
        } catch (const InputError& e) {
            CHECK(e.file() == path.string());
            return e.reason();
        }
        FAIL("no InputError for " << path);
        return std::string();
    };
    CHECK_THAT(refuse(folder.path), Catch::Contains("is a directory"));
    const auto fifo = folder.path / "pipe.obj";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    CHECK_THAT(refuse(fifo), Catch::Contains("is a FIFO"));  // before, this waited forever
    CHECK_THAT(refuse("/dev/zero"), Catch::Contains("is a character device"));
    const auto link = folder.path / "zero.obj";
    std::filesystem::create_symlink("/dev/zero", link);
    CHECK_THAT(refuse(link), Catch::Contains("is a character device"));
    CHECK_THAT(refuse(folder.path / "absent.obj"), Catch::Contains("no such mesh file"));
}

TEST_CASE("An mtllib that is a directory or a FIFO is named as what it is, not as missing", "[obj][robust]") {
    TempFolder folder;
    std::filesystem::create_directories(folder.path / "lib");
    REQUIRE(::mkfifo((folder.path / "pipe.mtl").c_str(), 0600) == 0);
    const auto error_for = [&](const std::string& library) {
        const auto file = folder.write("m.obj", "mtllib " + library + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        try {
            load_obj(file);
        } catch (const InputError& e) {
            CHECK(e.file() == file.string());
            CHECK(e.where() == "line 1");
            return e.reason();
        }
        FAIL("no InputError for mtllib " << library);
        return std::string();
    };
    CHECK(error_for("lib") == "material library " + (folder.path / "lib").string() +
                                  " is a directory, not a regular material library file");
    CHECK(error_for("pipe.mtl") == "material library " + (folder.path / "pipe.mtl").string() +
                                       " is a FIFO (named pipe), not a regular material library file");
    CHECK(error_for("absent.mtl") == "material library not found: " + (folder.path / "absent.mtl").string());
}
