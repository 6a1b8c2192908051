#include "cave/console/console_requests.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "cave/console/console_channel.hpp"
#include "cave/core/config.hpp"

namespace cave {

namespace {

bool name_char(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_'; }

std::string list_of_actions() {
    std::string out;
    for (const std::string& a : console_actions()) out += (out.empty() ? "" : ", ") + a;
    return out;
}

}  // namespace

std::variant<std::string, ConsoleRequestError> parse_instructor_request(std::string_view body) {
    const Json j = Json::parse(body.begin(), body.end(), nullptr, false);
    if (j.is_discarded()) return ConsoleRequestError{400, "the body is not JSON: expected {\"action\": \"" + console_actions()[0] + "\"}"};
    if (!j.is_object()) return ConsoleRequestError{400, "expected a JSON object {\"action\": ...}"};
    for (const auto& [key, value] : j.items())
        if (key != "action") return ConsoleRequestError{400, "unknown key '" + key + "' (only \"action\")"};
    const auto it = j.find("action");
    if (it == j.end()) return ConsoleRequestError{400, "missing \"action\" (" + list_of_actions() + ")"};
    if (!it->is_string()) return ConsoleRequestError{400, "\"action\" must be a string (" + list_of_actions() + ")"};
    const std::string action = it->get<std::string>();
    const auto& all = console_actions();
    if (std::find(all.begin(), all.end(), action) == all.end())
        return ConsoleRequestError{400, "unknown action '" + action + "' (" + list_of_actions() + ")"};
    return action;
}

std::variant<std::string, ConsoleRequestError> parse_debrief_request(std::string_view body) {
    const Json j = Json::parse(body.begin(), body.end(), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return ConsoleRequestError{400, "expected a JSON object {\"session\": \"ID\"} (a training record's id)"};
    for (const auto& [key, value] : j.items())
        if (key != "session") return ConsoleRequestError{400, "unknown key '" + key + "' (only \"session\")"};
    const auto it = j.find("session");
    if (it == j.end() || !it->is_string()) return ConsoleRequestError{400, "\"session\" must be a training record's id, a string"};
    const std::string id = it->get<std::string>();
    const bool uuid = id.size() == 36 && std::all_of(id.begin(), id.end(), [](char c) {
                          return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F') || c == '-';
                      });
    if (!uuid) return ConsoleRequestError{400, "\"session\": expected a training record's id (36 characters: hex digits and '-')"};
    return id;
}

std::variant<double, ConsoleRequestError> parse_session_time(std::string_view text) {
    if (text.empty() || text.size() > 32) return ConsoleRequestError{400, "t: expected seconds of session time, e.g. t=33.5"};
    const std::string s(text);
    char* end = nullptr;
    const double t = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(t) || t < 0)
        return ConsoleRequestError{400, "t: expected seconds of session time >= 0, got '" + s + "'"};
    return t;
}

bool valid_wall_name(std::string_view name) { return !name.empty() && name.size() <= 32 && std::all_of(name.begin(), name.end(), name_char); }

bool valid_trainee_filter(std::string_view name) {
    return !name.empty() && name.size() <= 64 &&
           std::all_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) >= 0x20 && c != 0x7f; });
}

std::string json_error(std::string_view message) { return Json{{"error", std::string(message)}}.dump(); }

bool same_secret(std::string_view a, std::string_view b) {
    unsigned char diff = a.size() == b.size() ? 0 : 1;
    const std::size_t n = std::max(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) {
        const auto x = static_cast<unsigned char>(i < a.size() ? a[i] : 0), y = static_cast<unsigned char>(i < b.size() ? b[i] : 0);
        diff = static_cast<unsigned char>(diff | (x ^ y));
    }
    return diff == 0;
}

std::string new_console_token() {
    std::random_device device;  // /dev/urandom
    std::string out;
    for (int i = 0; i < 4; ++i) {
        char part[9];
        std::snprintf(part, sizeof part, "%08x", static_cast<unsigned>(device()));
        out += part;
    }
    return out;
}

std::optional<std::string> console_token_problem(std::string_view token) {
    if (token.size() < 16 || token.size() > 128) return "a console token has 16 to 128 characters (use 32 random hex digits)";
    if (!std::all_of(token.begin(), token.end(), name_char)) return "a console token holds letters, digits, '-' and '_' only";
    return std::nullopt;
}

}  // namespace cave
