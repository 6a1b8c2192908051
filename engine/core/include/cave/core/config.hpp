#pragma once
// Reading JSON configuration with errors a user can act on.
//
// Every failure is a ConfigError whose message names the file, the JSON path (as a
// JSON Pointer, e.g. /entities/3/transform/position) and what was expected:
//   content/scenes/demo.json: /entities/3/transform/position: expected an array of 3 numbers, got a string
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cave/core/math.hpp"

namespace cave {

using Json = nlohmann::json;

class ConfigError : public std::runtime_error {
public:
    ConfigError(std::string file, std::string json_path, std::string problem);
    const std::string& file() const { return file_; }
    const std::string& json_path() const { return json_path_; }
    const std::string& problem() const { return problem_; }

private:
    std::string file_;
    std::string json_path_;
    std::string problem_;
};

// A parsed JSON document and the name it is reported under.
struct JsonDocument {
    std::string file;
    Json root;
};

// Throws ConfigError for a missing/unreadable file or malformed JSON (with line and column).
JsonDocument load_json_file(const std::filesystem::path& path);
// Parses text that came from `file_name` (for messages).
JsonDocument parse_json(std::string_view text, std::string file_name);

// A read-only view of one value inside a document, remembering where it is.
class ConfigNode {
public:
    ConfigNode(const Json& value, std::string file, std::string path = "");
    explicit ConfigNode(const JsonDocument& doc) : ConfigNode(doc.root, doc.file) {}

    const Json& json() const { return *value_; }
    const std::string& file() const { return file_; }
    const std::string& path() const { return path_; }  // JSON Pointer; "" is the root

    bool is_object() const { return value_->is_object(); }
    bool is_array() const { return value_->is_array(); }
    bool is_string() const { return value_->is_string(); }
    bool is_number() const { return value_->is_number(); }

    bool has(std::string_view key) const;
    ConfigNode operator[](std::string_view key) const;  // required member
    std::optional<ConfigNode> find(std::string_view key) const;  // optional member
    ConfigNode operator[](std::size_t index) const;  // array element
    std::size_t size() const;  // array length / object size
    std::vector<ConfigNode> elements() const;  // array elements (requires an array)
    std::vector<std::string> keys() const;  // object keys, document order not kept

    // Typed reads of this value.
    bool as_bool() const;
    double as_double() const;
    float as_float() const { return static_cast<float>(as_double()); }
    std::int64_t as_int() const;
    std::uint32_t as_uint32() const;
    std::string as_string() const;
    vec3 as_vec3() const;
    vec4 as_vec4() const;
    quat as_quat() const;  // [x, y, z, w] as in glTF; must be non-zero, is normalised

    // Typed reads of a member, required or with a default.
    template <class T>
    T get(std::string_view key) const {
        return read<T>((*this)[key]);
    }
    template <class T>
    T get_or(std::string_view key, T fallback) const {
        auto node = find(key);
        return node ? read<T>(*node) : fallback;
    }

    // A number member that must be more than zero / zero or more, `fallback` when absent
    // (a fallback outside the range makes the member required).
    float positive_or(std::string_view key, float fallback) const;
    float non_negative_or(std::string_view key, float fallback) const;

    // Rejects members not in `allowed`, so typos are errors instead of silently ignored.
    void expect_only(std::initializer_list<std::string_view> allowed) const;
    void expect_only(const std::vector<std::string_view>& allowed) const;
    // Requires this value to be an object / array.
    const ConfigNode& expect_object() const;
    const ConfigNode& expect_array() const;

    [[noreturn]] void fail(std::string_view problem) const;
    [[noreturn]] void fail_expected(std::string_view expected) const;  // "expected X, got Y"

private:
    template <class T>
    static T read(const ConfigNode& node);

    const Json* value_;
    std::string file_;
    std::string path_;
};

template <class T>
T ConfigNode::read(const ConfigNode& node) {
    if constexpr (std::is_same_v<T, bool>) return node.as_bool();
    else if constexpr (std::is_same_v<T, double>) return node.as_double();
    else if constexpr (std::is_same_v<T, float>) return node.as_float();
    else if constexpr (std::is_same_v<T, std::string>) return node.as_string();
    else if constexpr (std::is_same_v<T, std::uint32_t>) return node.as_uint32();
    else if constexpr (std::is_same_v<T, int>) return static_cast<int>(node.as_int());
    else if constexpr (std::is_same_v<T, std::int64_t>) return node.as_int();
    else if constexpr (std::is_same_v<T, vec3>) return node.as_vec3();
    else if constexpr (std::is_same_v<T, vec4>) return node.as_vec4();
    else if constexpr (std::is_same_v<T, quat>) return node.as_quat();
    else static_assert(sizeof(T) == 0, "unsupported config type");
}

// Describes a JSON value's type for messages: "a string", "an array of 2", "null", ...
std::string describe_json_type(const Json& value);

}  // namespace cave
