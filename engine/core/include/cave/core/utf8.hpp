#pragma once
// Text from outside (a database row, a recording's metadata, a device's name) on its way
// into JSON: nlohmann's dump() throws on a string that is not valid UTF-8, so a single bad
// byte in a hand-edited records file would end `cave records --json` or the console's
// history page. Such text is made valid here, each invalid sequence replaced by U+FFFD, so
// what can be read is still shown.
#include <string>
#include <string_view>

namespace cave {

bool is_valid_utf8(std::string_view text);
// `text` itself when it is valid UTF-8; else a copy with every byte that does not begin a
// well-formed sequence (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF)
// replaced by U+FFFD.
std::string valid_utf8(std::string text);

}  // namespace cave
