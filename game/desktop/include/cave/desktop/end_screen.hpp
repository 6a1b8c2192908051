#pragma once
// The end screen: a session's outcome, score and PASS table as its report.json says, with
// "Open the report" (the HTML, in the desktop's browser through xdg-open), "Try again",
// "Menu" and "Quit".
#include <filesystem>

#include "cave/core/config.hpp"
#include "cave/desktop/menu_window.hpp"

namespace cave {

enum class EndChoice { try_again, menu, quit };

// `report`: report.json's content; `html`: the report page beside it.
EndChoice run_end_screen(MenuWindow& window, const Json& report, const std::filesystem::path& html);

}  // namespace cave
