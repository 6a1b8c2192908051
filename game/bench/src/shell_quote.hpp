#pragma once
// A word for /bin/sh, quoted: the benchmarks run the `cave` program and the browser check
// through the shell (popen, system).
#include <string>

namespace cave {

inline std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

}  // namespace cave
