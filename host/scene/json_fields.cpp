// Stage 1, the scene: typed reads from a parsed JSON document, each failure an InputError.
#include "scene/json_fields.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace phongcl {

std::string member_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& parent, std::size_t index) {
    return parent + "[" + std::to_string(index) + "]";
}

namespace {

std::size_t edit_distance_ignoring_case(const std::string& a, const std::string& b) {
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            const std::size_t substitute = diagonal + (same ? 0 : 1);
            diagonal = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitute});
        }
    }
    return row[b.size()];
}

std::string type_name(const Json& value) {
    return value.is_number() ? "number" : value.type_name();
}

}  // namespace

std::string closest_name(const std::string& name, const std::vector<std::string>& candidates) {
    // About a third of the word may be wrong (at least one letter): catches typos, case
    // slips and wrong endings (rotation for rotate) without suggesting unrelated keys.
    const std::size_t allowed = std::max<std::size_t>(1, (name.size() + 1) / 3);
    std::string best;
    std::size_t best_distance = allowed + 1;
    for (const auto& candidate : candidates) {
        const std::size_t distance = edit_distance_ignoring_case(name, candidate);
        if (distance < best_distance) {
            best = candidate;
            best_distance = distance;
        }
    }
    return best;
}

std::string format_number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    return text;
}

std::string format_number(float value) {
    char text[32];
    for (int digits = 6; digits < 9; ++digits) {
        std::snprintf(text, sizeof text, "%.*g", digits, double(value));
        if (std::strtof(text, nullptr) == value) return text;
    }
    return format_number(double(value));
}

std::string format_magnitude(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", value);
    return text;
}

const Json* find_member(const Json& object, const char* key) {
    auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

void JsonFields::fail(const std::string& path, const std::string& reason) const {
    throw InputError(file_, path, reason);
}

void JsonFields::expect_object(const Json& value, const std::string& path) const {
    if (!value.is_object()) fail(path, "must be an object, got " + type_name(value));
}

void JsonFields::expect_object(const Json& value, const std::string& path,
                               std::initializer_list<const char*> known) const {
    expect_object(value, path);
    const std::vector<std::string> known_keys(known.begin(), known.end());
    for (auto it = value.begin(); it != value.end(); ++it) {
        if (std::find(known_keys.begin(), known_keys.end(), it.key()) != known_keys.end()) continue;
        std::string reason = "unknown key";
        const std::string suggestion = closest_name(it.key(), known_keys);
        if (!suggestion.empty()) reason += " (did you mean " + suggestion + "?)";
        fail(member_path(path, it.key()), reason);
    }
}

void JsonFields::expect_array(const Json& value, const std::string& path) const {
    if (!value.is_array()) fail(path, "must be an array, got " + type_name(value));
}

float JsonFields::number(const Json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, "must be a number, got " + type_name(value));
    const double number = value.get<double>();
    // The text form cannot spell NaN or infinity, but a value may still overflow a float.
    if (!std::isfinite(number) || std::abs(number) > std::numeric_limits<float>::max())
        fail(path, "must be a finite number that fits a float, got " + format_number(number));
    return static_cast<float>(number);
}

float JsonFields::number_in(const Json& value, const std::string& path, float low, float high) const {
    const float x = number(value, path);
    if (!(x >= low && x <= high))
        fail(path, "must be in [" + format_number(low) + ", " + format_number(high) + "], got " +
                       format_number(x));
    return x;
}

int JsonFields::integer_in(const Json& value, const std::string& path, int low, int high) const {
    if (!value.is_number()) fail(path, "must be a whole number, got " + type_name(value));
    const double x = value.get<double>();
    if (!std::isfinite(x) || x != std::floor(x)) fail(path, "must be a whole number, got " + format_number(x));
    if (x < low || x > high)
        fail(path, "must be in [" + std::to_string(low) + ", " + std::to_string(high) + "], got " +
                       format_number(x));
    return static_cast<int>(x);
}

bool JsonFields::boolean(const Json& value, const std::string& path) const {
    if (!value.is_boolean()) fail(path, "must be true or false, got " + type_name(value));
    return value.get<bool>();
}

std::string JsonFields::string(const Json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, "must be a string, got " + type_name(value));
    return value.get<std::string>();
}

std::string JsonFields::choice(const Json& value, const std::string& path,
                               const std::vector<std::string>& choices) const {
    const std::string text = string(value, path);
    if (std::find(choices.begin(), choices.end(), text) != choices.end()) return text;
    std::string listed;
    for (const auto& c : choices) listed += (listed.empty() ? "\"" : ", \"") + c + "\"";
    fail(path, "must be one of " + listed + ", got \"" + text + "\"");
}

std::vector<float> JsonFields::numbers(const Json& value, const std::string& path, std::size_t count) const {
    if (!value.is_array() || value.size() != count)
        fail(path, "must be an array of " + std::to_string(count) + " numbers, got " +
                       (value.is_array() ? "an array of " + std::to_string(value.size()) : type_name(value)));
    std::vector<float> result;
    for (std::size_t i = 0; i < count; ++i) result.push_back(number(value[i], element_path(path, i)));
    return result;
}

glm::vec3 JsonFields::vec3(const Json& value, const std::string& path) const {
    const auto n = numbers(value, path, 3);
    return {n[0], n[1], n[2]};
}

glm::vec4 JsonFields::vec4(const Json& value, const std::string& path) const {
    const auto n = numbers(value, path, 4);
    return {n[0], n[1], n[2], n[3]};
}

glm::vec3 JsonFields::color(const Json& value, const std::string& path) const {
    const glm::vec3 c = vec3(value, path);
    for (int i = 0; i < 3; ++i)
        if (c[i] < 0.0f)
            fail(element_path(path, static_cast<std::size_t>(i)),
                 "a color channel must be ≥ 0, got " + format_number(c[i]));
    return c;
}

glm::vec3 JsonFields::unit_color(const Json& value, const std::string& path) const {
    const glm::vec3 c = color(value, path);
    for (int i = 0; i < 3; ++i)
        if (c[i] > 1.0f)
            fail(element_path(path, static_cast<std::size_t>(i)),
                 "must be in [0, 1] (a pixel's final color, not light: nothing clamps it), got " + format_number(c[i]));
    return c;
}

}  // namespace phongcl
