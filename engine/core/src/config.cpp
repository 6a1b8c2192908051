#include "cave/core/config.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace cave {

namespace {

std::string escape_pointer_token(std::string_view key) {
    std::string out;
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

// Line and column of a byte offset, for parse errors.
std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t byte) {
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
    return {line, column};
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string json_path, std::string problem)
    : std::runtime_error(file + ": " + (json_path.empty() ? std::string("(root)") : json_path) + ": " + problem),
      file_(std::move(file)),
      json_path_(std::move(json_path)),
      problem_(std::move(problem)) {}

JsonDocument parse_json(std::string_view text, std::string file_name) {
    try {
        Json root = Json::parse(text);
        return JsonDocument{std::move(file_name), std::move(root)};
    } catch (const Json::parse_error& e) {
        // e.byte is 1-based and points just past where parsing stopped.
        const auto [line, column] = line_column(text, e.byte > 0 ? e.byte - 1 : 0);
        std::string what = e.what();
        // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: " prefix.
        if (auto colon = what.find(": "); colon != std::string::npos) what = what.substr(colon + 2);
        throw ConfigError(std::move(file_name), "",
                          "malformed JSON at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + what);
    } catch (const Json::exception& e) {
        // Not a syntax error but still the text's fault: a number past a double's range
        // ("1e400" is out_of_range 406), bytes that are not UTF-8.
        std::string what = e.what();
        if (auto bracket = what.find("] "); bracket != std::string::npos) what = what.substr(bracket + 2);
        throw ConfigError(std::move(file_name), "", "malformed JSON: " + what);
    }
}

JsonDocument load_json_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ConfigError(path.string(), "", "cannot open file (does it exist?)");
    std::ostringstream text;
    text << in.rdbuf();
    return parse_json(text.str(), path.string());
}

std::string describe_json_type(const Json& value) {
    switch (value.type()) {
        case Json::value_t::null: return "null";
        case Json::value_t::boolean: return "a boolean";
        case Json::value_t::string: return "a string";
        case Json::value_t::number_integer:
        case Json::value_t::number_unsigned:
        case Json::value_t::number_float: return "a number (" + value.dump() + ")";
        case Json::value_t::object: return "an object";
        case Json::value_t::array: return "an array of " + std::to_string(value.size());
        default: return "an unsupported value";
    }
}

ConfigNode::ConfigNode(const Json& value, std::string file, std::string path) : value_(&value), file_(std::move(file)), path_(std::move(path)) {}

void ConfigNode::fail(std::string_view problem) const { throw ConfigError(file_, path_, std::string(problem)); }

void ConfigNode::fail_expected(std::string_view expected) const {
    fail("expected " + std::string(expected) + ", got " + describe_json_type(*value_));
}

const ConfigNode& ConfigNode::expect_object() const {
    if (!value_->is_object()) fail_expected("an object");
    return *this;
}

const ConfigNode& ConfigNode::expect_array() const {
    if (!value_->is_array()) fail_expected("an array");
    return *this;
}

bool ConfigNode::has(std::string_view key) const { return value_->is_object() && value_->find(key) != value_->end(); }

std::optional<ConfigNode> ConfigNode::find(std::string_view key) const {
    expect_object();
    auto it = value_->find(key);
    if (it == value_->end()) return std::nullopt;
    return ConfigNode(*it, file_, path_ + "/" + escape_pointer_token(key));
}

ConfigNode ConfigNode::operator[](std::string_view key) const {
    auto node = find(key);
    if (!node) fail("missing required field \"" + std::string(key) + "\"");
    return *node;
}

ConfigNode ConfigNode::operator[](std::size_t index) const {
    expect_array();
    if (index >= value_->size()) fail("index " + std::to_string(index) + " out of range (" + std::to_string(value_->size()) + " elements)");
    return ConfigNode((*value_)[index], file_, path_ + "/" + std::to_string(index));
}

std::size_t ConfigNode::size() const { return value_->is_structured() ? value_->size() : 0; }

std::vector<ConfigNode> ConfigNode::elements() const {
    expect_array();
    std::vector<ConfigNode> out;
    out.reserve(value_->size());
    for (std::size_t i = 0; i < value_->size(); ++i) out.push_back((*this)[i]);
    return out;
}

std::vector<std::string> ConfigNode::keys() const {
    expect_object();
    std::vector<std::string> out;
    for (auto it = value_->begin(); it != value_->end(); ++it) out.push_back(it.key());
    return out;
}

void ConfigNode::expect_only(std::initializer_list<std::string_view> allowed) const { expect_only(std::vector<std::string_view>(allowed)); }

void ConfigNode::expect_only(const std::vector<std::string_view>& allowed) const {
    expect_object();
    for (auto it = value_->begin(); it != value_->end(); ++it) {
        bool known = false;
        for (auto name : allowed) known = known || name == it.key();
        if (!known) {
            std::string list;
            for (auto name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
            ConfigNode(*it, file_, path_ + "/" + escape_pointer_token(it.key())).fail("unknown field \"" + it.key() + "\" (allowed: " + list + ")");
        }
    }
}

bool ConfigNode::as_bool() const {
    if (!value_->is_boolean()) fail_expected("true or false");
    return value_->get<bool>();
}

float ConfigNode::positive_or(std::string_view key, float fallback) const {
    const float v = get_or<float>(key, fallback);
    if (!(v > 0.0f)) (*this)[key].fail_expected("a number more than zero");
    return v;
}

float ConfigNode::non_negative_or(std::string_view key, float fallback) const {
    const float v = get_or<float>(key, fallback);
    if (!(v >= 0.0f)) (*this)[key].fail_expected("a number, zero or more");
    return v;
}

double ConfigNode::as_double() const {
    if (!value_->is_number()) fail_expected("a number");
    const double v = value_->get<double>();
    if (!std::isfinite(v)) fail_expected("a finite number");
    return v;
}

std::int64_t ConfigNode::as_int() const {
    if (value_->is_number_integer()) return value_->get<std::int64_t>();
    if (value_->is_number_float()) {
        const double v = value_->get<double>();
        if (std::floor(v) == v && std::fabs(v) < 9.0e15) return static_cast<std::int64_t>(v);
    }
    fail_expected("an integer");
}

std::uint32_t ConfigNode::as_uint32() const {
    const std::int64_t v = as_int();
    if (v < 0 || v > std::numeric_limits<std::uint32_t>::max()) fail_expected("a non-negative 32-bit integer");
    return static_cast<std::uint32_t>(v);
}

std::string ConfigNode::as_string() const {
    if (!value_->is_string()) fail_expected("a string");
    return value_->get<std::string>();
}

namespace {
template <int N>
glm::vec<N, float> read_vector(const ConfigNode& node) {
    const Json& j = node.json();
    bool ok = j.is_array() && j.size() == N;
    for (std::size_t i = 0; ok && i < N; ++i) ok = j[i].is_number() && std::isfinite(j[i].get<double>());
    if (!ok) node.fail_expected("an array of " + std::to_string(N) + " numbers");
    glm::vec<N, float> v;
    for (int i = 0; i < N; ++i) v[i] = j[static_cast<std::size_t>(i)].get<float>();
    return v;
}
}  // namespace

vec3 ConfigNode::as_vec3() const { return read_vector<3>(*this); }
vec4 ConfigNode::as_vec4() const { return read_vector<4>(*this); }

quat ConfigNode::as_quat() const {
    const vec4 v = read_vector<4>(*this);
    if (glm::dot(v, v) < 1e-12f) fail("expected a non-zero quaternion [x, y, z, w]");
    const vec4 n = glm::normalize(v);
    return quat(n.w, n.x, n.y, n.z);
}

}  // namespace cave
