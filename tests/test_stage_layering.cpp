// The folders of host/ follow the pipeline one way: a folder includes only itself and earlier
// stages. An include against the flow (geometry reaching into gbuffer/, say) would let a cycle
// between folders grow unseen; this test names the file and the line that does it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The stages in pipeline order. support/ holds what any stage may use; cl/ (the OpenCL runtime)
// is used by shading and later; distributed/ (MPI, the ranks of a job) runs render's frames
// across processes; cli/ parses the command line and runs its subcommands for main.cpp.
const std::vector<std::string> kStageOrder = {"support", "scene",  "geometry",    "gbuffer", "cl",
                                              "shading", "image",  "render",      "distributed", "cli"};

// Includes of other host/ folders: `#include "folder/file.h"`. Root headers (errors.h) and
// kernels/ are shared by every stage and are not folders of host/.
struct FolderInclude {
    std::string from, to;  // folders
    std::string where;     // file:line
};

std::vector<FolderInclude> folder_includes(const fs::path& host) {
    const std::regex include(R"(^\s*#\s*include\s*"([a-z_]+)/[^"]+")");
    std::vector<FolderInclude> out;
    for (const auto& entry : fs::recursive_directory_iterator(host)) {
        if (!entry.is_regular_file()) continue;
        const std::string ext = entry.path().extension().string();
        if (ext != ".h" && ext != ".cpp") continue;
        const fs::path relative = fs::relative(entry.path(), host);
        if (std::distance(relative.begin(), relative.end()) < 2) continue;  // main.cpp, errors.h
        const std::string from = relative.begin()->string();
        std::ifstream in(entry.path());
        std::string line;
        for (int number = 1; std::getline(in, line); ++number) {
            std::smatch m;
            if (std::regex_search(line, m, include) && m[1] != "kernels")
                out.push_back({from, m[1], relative.string() + ":" + std::to_string(number)});
        }
    }
    return out;
}

int stage_of(const std::string& folder) {
    const auto it = std::find(kStageOrder.begin(), kStageOrder.end(), folder);
    return it == kStageOrder.end() ? -1 : int(it - kStageOrder.begin());
}

}  // namespace

TEST_CASE("Every folder of host/ is a stage of the pipeline", "[layering]") {
    for (const auto& entry : fs::directory_iterator(PHONGCL_HOST_DIR))
        if (entry.is_directory()) {
            INFO("host/" << entry.path().filename().string()
                         << "/ is not in kStageOrder of tests/test_stage_layering.cpp: give it its place");
            CHECK(stage_of(entry.path().filename().string()) >= 0);
        }
}

TEST_CASE("No folder of host/ includes a later stage, so no two folders include each other", "[layering]") {
    const std::vector<FolderInclude> includes = folder_includes(PHONGCL_HOST_DIR);
    REQUIRE(includes.size() > 50);  // the scan found the sources
    for (const FolderInclude& i : includes) {
        INFO(i.where << ": " << i.from << "/ includes " << i.to << "/, a later stage of the pipeline");
        CHECK(stage_of(i.to) >= 0);
        CHECK(stage_of(i.to) <= stage_of(i.from));
    }
}

TEST_CASE("The folder include graph has no cycle", "[layering]") {
    // Implied by the order above, but checked on its own: should someone loosen the order,
    // a cycle is still caught.
    std::map<std::string, std::set<std::string>> edges;
    for (const FolderInclude& i : folder_includes(PHONGCL_HOST_DIR))
        if (i.from != i.to) edges[i.from].insert(i.to);
    std::map<std::string, int> state;  // 0 unvisited, 1 on the path, 2 done
    std::vector<std::string> path;
    std::string cycle;
    std::function<void(const std::string&)> visit = [&](const std::string& node) {
        state[node] = 1;
        path.push_back(node);
        for (const std::string& next : edges[node]) {
            if (!cycle.empty()) break;
            if (state[next] == 1) {
                for (auto it = std::find(path.begin(), path.end(), next); it != path.end(); ++it) cycle += *it + " → ";
                cycle += next;
            } else if (state[next] == 0) {
                visit(next);
            }
        }
        path.pop_back();
        state[node] = 2;
    };
    for (const auto& [node, targets] : edges)
        if (state[node] == 0) visit(node);
    INFO("folders including each other: " << cycle);
    CHECK(cycle.empty());
}
