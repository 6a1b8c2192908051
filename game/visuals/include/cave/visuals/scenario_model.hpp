#pragma once
// A scenario's building as a glTF model (binary .glb): every static part a node placing
// one shared unit cube, a material per colour. `cave make-models` writes them for the
// scenarios in content/scenarios, so the buildings open in any glTF viewer (and in
// `cave render --scene`); the game itself builds the same parts from the scenario file.
#include <filesystem>

#include "cave/training/scenario.hpp"

namespace cave {

// Throws std::runtime_error naming the file when it cannot be written.
void write_scenario_model(const training::Scenario& scenario, const std::filesystem::path& file);

}  // namespace cave
