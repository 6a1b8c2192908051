// libFuzzer: arbitrary bytes as the console's request bodies and parameters (tools/fuzz):
// the JSON handlers must answer an action or a 400 with a message, never crash or hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "cave/console/console_requests.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto action = cave::parse_instructor_request(text);
    if (const auto* e = std::get_if<cave::ConsoleRequestError>(&action)) {
        if (e->status != 400 || e->message.empty()) __builtin_trap();
        (void)cave::json_error(e->message);
    }
    const auto session = cave::parse_debrief_request(text);
    if (const auto* e = std::get_if<cave::ConsoleRequestError>(&session); e && (e->status != 400 || e->message.empty())) __builtin_trap();
    if (const auto* id = std::get_if<std::string>(&session); id && id->size() != 36) __builtin_trap();
    (void)cave::parse_session_time(text);
    (void)cave::valid_wall_name(text);
    (void)cave::valid_trainee_filter(text);
    (void)cave::console_token_problem(text);
    (void)cave::same_secret(text, "0123456789abcdef0123456789abcdef");
    return 0;
}
