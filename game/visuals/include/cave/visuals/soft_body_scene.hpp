#pragma once
// Soft bodies in scene files: the "soft_body" component (docs/scene-format.md). A cloth or a
// voxel body, placed by its entity's transform, simulated by the engine's PBD system and
// drawn as a dynamic mesh (soft_body_mesh.hpp).
#include "cave/scene/scene_loader.hpp"

namespace cave {

// Registers the "soft_body" reader.
void add_soft_body_reader(ComponentReaders& readers);

// The components the game's scenes may use beyond the scene module's own.
ComponentReaders game_scene_components();

}  // namespace cave
