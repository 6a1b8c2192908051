#pragma once
// The game a session runs on top of its scene (the training game, game/play); the demo
// scene runs none. Kept apart from the session so a game needs nothing of the session's
// machinery (renderer, devices, cluster) to implement it.
#include <cstdint>
#include <optional>

#include "cave/core/math.hpp"

namespace cave {

class World;
class AssetStore;
struct ScreenLayer;
struct UiInput;
class Schedule;
class SessionInput;

// The session calls install once, after the scene, the input and the renderer exist; the
// game adds its entities and systems to the schedule. Entities that only show the game
// (its visuals) carry RenderOnly, so the state hash stays the simulation's.
class SessionGame {
public:
    virtual ~SessionGame() = default;
    virtual void install(World& world, AssetStore& assets, Schedule& schedule, const SessionInput* input) = 0;
    // The display rig's frame in the world: navigation moves the CAVE through the scene,
    // the tracked head moves within it (the paper's FPS_Cave_Controller).
    virtual mat4 rig_to_world() const = 0;
    virtual std::uint64_t state_hash() const = 0;
    // The session may end before its duration (the fire is out, the agent is spent).
    virtual bool finished() const { return false; }
    // The extinguisher as the sound hears it (world frame); none: the Spray button at the
    // action map's aim ray.
    struct Discharge {
        bool spraying = false;
        float fill = 1;  // agent left, 0..1
        vec3 nozzle{0.0f}, direction{0, 0, -1};
    };
    virtual std::optional<Discharge> discharge() const { return std::nullopt; }
    // What the game draws on the output image itself (a HUD, a menu), into the frame's
    // screen layer: `size` is the image in pixels, `time` the session's, `input` the
    // window's cursor, buttons and keys (none headless). Called by the presentation for
    // each frame it draws, after the scene's draw list; it must not change the game (what
    // a menu does reaches it as recorded input).
    virtual void draw_screen(ScreenLayer& /*out*/, glm::uvec2 /*size*/, double /*time*/, const UiInput* /*input*/) {}
    // A menu asked to leave the session (a window's "quit to the menu"): it ends as when
    // its window is closed.
    virtual bool quit_requested() const { return false; }
    // The player's volume, 0..1, for every audio bus (a desktop's settings).
    virtual float volume() const { return 1.0f; }
};

}  // namespace cave
