#pragma once
// Text as line strokes (stb_easy_font's glyphs: each stroke one segment), for the words
// the game shows on the CAVE's walls -- the paper's on-screen instructions -- drawn by the
// renderer's overlay lines, so no font texture is needed.
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/scene/components.hpp"

namespace cave {

// Appends the strokes of `text` (one line) starting at `origin`, `right` and `down`
// spanning one font unit each (a capital is 7 units high, a character about 6 wide).
void stroke_text(std::string_view text, vec3 origin, vec3 right, vec3 down, vec4 color, std::vector<LineSegment>& out);
// Splits `text` into lines of at most `columns` characters at spaces.
std::vector<std::string> wrap_text(std::string_view text, std::size_t columns);

}  // namespace cave
