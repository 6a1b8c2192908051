#pragma once
// A picture of a crowd as it is now, rendered headless: mannequins coloured by emotion
// (sad blue, neutral grey, happy yellow, as in the paper's Fig. 2; fear reddens them),
// turned to their heading and leaning with their posture, calming agents green; walls,
// fires and the navigation graph. `cave crowd-sim --png` writes it.
#include <cstdint>
#include <string>

#include "cave/crowd/crowd.hpp"
#include "cave/render/context.hpp"

namespace cave {

// Returns the number of validation errors (0 when validation is off).
std::uint64_t render_crowd_png(const CrowdSystem& crowd, const std::string& path, std::uint32_t width, std::uint32_t height,
                               const GpuOptions& gpu_options);

}  // namespace cave
