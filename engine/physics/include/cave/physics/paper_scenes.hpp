#pragma once
// The three test beds of Fratarcangeli & Pellacini, Table 1, generated to the paper's counts:
//   scene0: four fixed 60 x 20 cloths in wind, stretch + bending (4,800 particles,
//           13,764 stretch, 13,140 bending);
//   scene1: sixteen 30 x 30 cloths stacked, falling onto a capsule (14,400 particles,
//           41,296 stretch);
//   scene2: a voxelised blob, stretch + tetrahedra (about 10,452 particles, 52,387 stretch,
//           32,087 tetrahedra in the paper; ours: see make_paper_scene's counts).
#include <string>

#include "cave/physics/pbd.hpp"

namespace cave {

struct PaperTimes {
    double cpu_single, cpu_multi, gpu;  // ms per frame, Table 1
};

PbdSystem make_paper_scene(int scene);  // 0, 1 or 2; finalize() not yet called
PaperTimes paper_times(int scene);

}  // namespace cave
