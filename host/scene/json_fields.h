// Stage 1, the scene: typed reads from a parsed JSON document, each failure an InputError
// that names the file, the key's JSON path (`lights[3].spotCutoff`) and the reason.
#pragma once

#include "errors.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <vector>

namespace phongcl {

// Objects keep their keys in file order, so named materials are numbered as written.
using Json = nlohmann::ordered_json;

// `parent.key`, or `key` at the root.
std::string member_path(const std::string& parent, const std::string& key);
// `parent[index]`.
std::string element_path(const std::string& parent, std::size_t index);

// The candidate closest to `name` by edit distance (ignoring case), or "" when none is close
// enough to be a plausible typo.
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);

// A number as a message shows it: shortest form, no trailing zeros.
std::string format_number(double value);
// A float as its shortest decimal that reads back as the same float: 0.2, where the float's own
// digits (0.200000003) would read as a different number than the file wrote.
std::string format_number(float value);
// A magnitude to three digits, where a float's rounding shown in full would only be noise.
std::string format_magnitude(double value);

class JsonFields {
public:
    explicit JsonFields(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& path, const std::string& reason) const;

    // Rejects anything but a JSON object, and any key outside `known` (suggesting the
    // closest known key, since a misspelt key would otherwise silently keep its default).
    void expect_object(const Json& value, const std::string& path,
                       std::initializer_list<const char*> known) const;
    void expect_object(const Json& value, const std::string& path) const;
    void expect_array(const Json& value, const std::string& path) const;

    // A finite number that fits a float.
    float number(const Json& value, const std::string& path) const;
    float number_in(const Json& value, const std::string& path, float low, float high) const;
    // A whole number in [low, high]; 640.0 counts as whole, 640.5 does not.
    int integer_in(const Json& value, const std::string& path, int low, int high) const;
    bool boolean(const Json& value, const std::string& path) const;
    std::string string(const Json& value, const std::string& path) const;
    // The string, which must be one of `choices`.
    std::string choice(const Json& value, const std::string& path,
                       const std::vector<std::string>& choices) const;

    glm::vec3 vec3(const Json& value, const std::string& path) const;
    glm::vec4 vec4(const Json& value, const std::string& path) const;
    // A vec3 with every channel ≥ 0 (not capped: lights brighter than 1 are meaningful, and
    // the shaded sum is clamped to [0,1] at the end).
    glm::vec3 color(const Json& value, const std::string& path) const;
    // A color with every channel in [0, 1]: for a final pixel color (the background, the
    // depth cue's atmosphere), which no clamp follows.
    glm::vec3 unit_color(const Json& value, const std::string& path) const;

private:
    std::vector<float> numbers(const Json& value, const std::string& path, std::size_t count) const;

    std::string file_;
};

// The member `key` of a JSON object, or nullptr when absent.
const Json* find_member(const Json& object, const char* key);

}  // namespace phongcl
