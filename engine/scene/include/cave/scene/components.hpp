#pragma once
// Unity-like components. Transform lives in transform.hpp; Behaviour in behaviour.hpp.
#include <string>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/ecs/entity.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

struct Name {
    std::string value;
};

// Marks an entity that only shows the simulation (a game's visuals: the building's
// instances, the flames, the extinguisher in the hand): hash_scene_state leaves it out, so
// a session's state hash is the simulation's alone, the same whether it is rendered.
struct RenderOnly {};

struct Camera {
    enum class Projection { perspective, orthographic };
    Projection projection = Projection::perspective;
    float yfov = glm::radians(60.0f);  // perspective: vertical field of view, radians
    float aspect = 0.0f;  // 0: use the viewport's aspect ratio
    float xmag = 1.0f;  // orthographic half-width
    float ymag = 1.0f;  // orthographic half-height
    float znear = 0.1f;
    float zfar = 1000.0f;  // perspective: 0 means infinite
    bool primary = false;  // the camera `cave render` uses when none is named

    // Right-handed view space looking down -z, Vulkan clip space (depth 0..1, y down is
    // the renderer's business: this is the glTF/OpenGL-convention projection).
    mat4 projection_matrix(float viewport_aspect) const;
};

struct MeshRenderer {
    MeshHandle mesh;
    MaterialHandle material_override;  // invalid: each primitive's own material
    bool visible = true;
};

// Many copies of one mesh drawn by one entity (crowds, debris, test grids): each
// instance has a transform relative to the entity and a colour that tints the material.
struct MeshInstance {
    mat4 local{1.0f};
    vec4 color{1.0f};
};
struct MeshInstances {
    MeshHandle mesh;
    MaterialHandle material;  // invalid: each primitive's own material
    std::vector<MeshInstance> instances;
};

// Line segments drawn unlit, for debugging and instructor overlays (aim rays, the
// navigation graph). Points are in the entity's space.
struct LineSegment {
    vec3 a{0.0f};
    vec3 b{0.0f};
    vec4 color{1.0f};
};
struct DebugLines {
    std::vector<LineSegment> segments;
    bool depth_test = true;  // false: always on top
};

// Camera-facing sprites (fire, smoke, extinguisher spray). The simulation that moves
// them lives elsewhere; this is what the renderer draws. Positions are in world space.
struct Particle {
    vec3 position{0.0f};
    float size = 0.1f;  // world-space edge length of the sprite
    vec4 color{1.0f};  // alpha fades the sprite; with a flip-book, it tints the frame
    float frame = -1;  // the flip-book's frame (fractions blend two); < 0: a soft round sprite
};
enum class ParticleBlend { alpha, additive };
struct ParticleSystem {
    std::vector<Particle> particles;
    ParticleBlend blend = ParticleBlend::alpha;
    // An atlas of frames played row by row (flames: docs/fire.md). One flip-book per blend
    // is drawn in a frame: the first system of that blend that names one.
    TextureHandle flipbook;
    std::uint32_t flipbook_columns = 1, flipbook_rows = 1;
    // Soft particles: a sprite fades out where it comes within this distance in front of
    // what it overlaps (the floor, a wall) instead of cutting a hard line through it. 0: off.
    float soft_m = 0;
};

// A box of smoke (world frame, axis-aligned; no Transform): what a view ray passes through
// inside it dims what lies behind to the smoke's colour as exp(-extinction x length), so a
// point 3 / extinction away is at 5 % contrast -- Jin's visibility for reflecting objects.
// The renderer takes the first few (max_smoke_volumes in draw_list.hpp) in entity order.
struct SmokeVolume {
    vec3 min{0.0f}, max{0.0f};
    float extinction_per_m = 0;
    float brightness = 1;  // scales the smoke's grey (lit by the room, or by the fire below)
};

struct Light {
    enum class Type { directional, point, spot };
    Type type = Type::directional;
    vec3 color{1.0f};
    float intensity = 1.0f;
    float range = 0.0f;  // point/spot: 0 means unlimited
    float inner_cone = 0.0f;
    float outer_cone = glm::radians(45.0f);
};

// A sound source on an entity (engine/audio plays it at the entity's world position).
struct AudioSource {
    std::string clip;  // a sound's name: content/sounds/<clip>.wav or a built-in one
    float gain = 1.0f;
    float pitch = 1.0f;
    bool loop = false;
    bool spatial = true;  // false: heard as is, wherever the listener is (music, voice-over)
    bool play_on_start = true;
    bool stream = false;  // read from its file while playing (long sounds)
    std::string bus = "effects";  // effects, voice or ambience: each category has its own gain
    float reference_distance = 1.0f;  // inverse distance, clamped: full gain up to here
    float max_distance = 100.0f;  // no further attenuation beyond
    float rolloff = 1.0f;
    float cone_inner_deg = 360.0f, cone_outer_deg = 360.0f, cone_outer_gain = 0.0f;  // directional: along the entity's -z
};

// Plays an animation clip on the entities created for the model's nodes.
struct Animator {
    AnimationClipHandle clip;
    std::vector<Entity> node_entities;  // model node index -> entity
    float time = 0.0f;
    float speed = 1.0f;
    bool loop = true;
    bool playing = true;
};

// A skinned mesh's joints as entities of this instance.
struct SkinnedMesh {
    SkinHandle skin;
    std::vector<Entity> joints;
};

}  // namespace cave
