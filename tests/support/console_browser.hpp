#pragma once
// The console's page in a real browser from tests: node tools/console-check/check.mjs MODE
// URL OUT [ARG] (headless Chromium through puppeteer-core), and what it saw as JSON -- or
// {"error": ...} saying why there is nothing to see.
#include <cstdio>
#include <filesystem>
#include <string>

#include "cave/core/config.hpp"
#include "cave_cli.hpp"

namespace cave::test {

inline Json console_browser(const std::string& mode, const std::string& url, const std::filesystem::path& out, const std::string& arg = "") {
    const std::filesystem::path dir = std::filesystem::path(CAVE_SOURCE_DIR) / "tools" / "console-check";
    if (!std::filesystem::exists(dir / "node_modules" / "puppeteer-core"))
        return Json{{"error", "tools/console-check has no node_modules: run tools/setup"}};
    const std::string command =
        "node " + (dir / "check.mjs").string() + " " + mode + " '" + url + "' " + out.string() + (arg.empty() ? "" : " " + arg);
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    std::string text;
    char buffer[65536];
    while (pipe && std::fgets(buffer, sizeof buffer, pipe)) text += buffer;
    if (pipe) pclose(pipe);
    const Json j = Json::parse(last_line(text), nullptr, false);
    return j.is_discarded() ? Json{{"error", "the browser check printed no JSON: " + text.substr(0, 2000)}} : j;
}

}  // namespace cave::test
