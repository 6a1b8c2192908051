#pragma once
// The console's request bodies and parameters, parsed without the server (so they can be
// fuzzed alone): every malformed one is a 400 answer with a message saying what is wrong.
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace cave {

struct ConsoleRequestError {
    int status = 400;
    std::string message;
};

// POST /api/instructor: {"action": "pause" | "resume" | ...} (console_actions()); other
// keys refused, so a typo is not silently ignored.
std::variant<std::string, ConsoleRequestError> parse_instructor_request(std::string_view body);
// POST /api/debrief: {"session": ID} -- a training record's id (a UUID: 36 hex digits and
// hyphens); other keys refused.
std::variant<std::string, ConsoleRequestError> parse_debrief_request(std::string_view body);
// ?t=S: seconds of session time, a finite number >= 0.
std::variant<double, ConsoleRequestError> parse_session_time(std::string_view text);
// A wall's name as a URL may carry it: 1-32 letters, digits, '-' or '_'.
bool valid_wall_name(std::string_view name);
// A trainee pseudonym as the records keep it (a filter: 1-64 printable characters).
bool valid_trainee_filter(std::string_view name);
// {"error": message} as JSON text.
std::string json_error(std::string_view message);
// Constant-time comparison (a token's bytes leak nothing through the time it takes).
bool same_secret(std::string_view a, std::string_view b);
// A fresh console token: 128 random bits as 32 hex digits.
std::string new_console_token();
// A --console-token: 16-128 letters, digits, '-' or '_'; the reason when not.
std::optional<std::string> console_token_problem(std::string_view token);

}  // namespace cave
