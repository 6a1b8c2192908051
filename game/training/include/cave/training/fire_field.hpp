#pragma once
// Fire as a field over the scene's burnable surfaces. Each surface (a rectangle of fuel:
// a carpet, a sofa's seat, a pool of spilt fuel) is cut into square cells; a cell holds
// its fuel, its heat (0 cold .. 1 a fully developed fire) and whether it is alight. A
// burning cell heats itself towards 1 while it has fuel and heats its neighbours -- more
// those above it, flames rise -- so a fire grows by adjacency and heat; a cell ignites
// once its heat passes the ignition heat. Its flames stand on the cell's centre, as high
// as the cell's intensity says.
//
// Extinguishing agent lands on a cell (agent_spray.hpp decides where): agent at the base
// of the flames knocks them down once enough of it has arrived within a short time
// (agent that trickles in blows away again), and cools the cell by the agent's cooling
// power; agent at the flame tips counts for a fraction only. The two fire classes:
//  - A (solids): a knocked-down cell still glows. If its heat is above the rekindle heat
//    when the glow has had `rekindle_delay_s`, it flares up again (a rekindle) -- unless
//    agent kept arriving until it cooled below that: only then is it fully out.
//  - B (liquids): knocked-down fuel vapour lies under a short-lived blanket of agent. When
//    the blanket is gone and a burning neighbour is left, the cell flashes back -- so a
//    pool must be swept faster than the blanket lasts.
// Deterministic: one thread, fixed order, no clock of its own (the caller's fixed step).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cave/core/math.hpp"

namespace cave::training {

// F: cooking oil (EN 2's class F). Its cells burn and are knocked down as B's are, but
// whether the oil lights again is the oil's own temperature's doing (oil_pan.hpp), so the
// field neither re-ignites nor counts as glowing a class F cell that is not burning.
enum class FireClass : std::uint8_t { A, B, F };
const char* to_string(FireClass c);

struct BurnableSurface {
    std::string name;
    vec3 origin{0.0f};  // a corner, metres, world frame
    vec3 u{1, 0, 0}, v{0, 0, 1};  // the rectangle's edges from the corner
    FireClass fire_class = FireClass::A;
    float fuel_kg_per_m2 = 8.0f;  // what burns (wood, textiles ~ 5-20 kg/m^2)
    float cell_size = 0.25f;  // metres; the cells are as close to this as the edges allow
};

struct FireParams {
    float ignition_heat = 0.35f;  // a cell above it ignites (when it has fuel)
    float heat_rise_per_s = 0.35f;  // a burning cell's approach to full heat
    float cooling_per_s = 0.02f;  // a cell that does not burn loses heat
    float spread_per_s = 0.06f;  // heat each burning neighbour passes per second (times its heat)
    float upward_spread_factor = 2.5f;  // neighbours higher up get this much more (flames rise)
    float burn_kg_per_m2_s = 0.012f;  // fuel a fully developed cell consumes
    float flame_height_a = 1.1f;  // metres at intensity 1
    float flame_height_b = 1.6f;
    float base_band = 0.35f;  // of the flame height: below it agent hits the "base"
    float base_band_min_m = 0.3f;  // ... and never less than this
    float tip_efficiency = 0.1f;  // agent at the flame tips counts this much
    float knockdown_kg_per_m2 = 0.35f;  // agent (counted at the base) that puts a cell's flames out
    float agent_decay_per_s = 1.5f;  // agent on a burning cell blows away at this rate
    float rekindle_heat = 0.25f;  // class A: a glowing cell above it flares up again ...
    float rekindle_delay_s = 4.0f;  // ... after this long
    float out_heat = 0.1f;  // below it a cell counts as cold
    float blanket_s = 1.2f;  // class B: how long knocked-down fuel stays covered
};

// Where agent landed, for the scoring.
enum class AgentHit : std::uint8_t { none, base, tip, fuel };  // fuel: a cell that does not burn

struct FireStats {
    std::uint32_t cells = 0, burning = 0, glowing = 0;  // glowing: not burning, above the rekindle heat
    float intensity_sum = 0;  // sum of burning cells' intensity
    float burning_area_m2 = 0;
    float max_heat = 0;
    std::uint32_t rekindles = 0, flashbacks = 0, ignitions = 0;
};

class FireField {
public:
    FireField(std::vector<BurnableSurface> surfaces, FireParams params = {});

    // Sets the cell nearest `point` (of any surface) alight at full heat; returns its index.
    std::uint32_t ignite_nearest(vec3 point);
    void ignite(std::uint32_t cell);

    // One fixed step.
    void step(float dt);

    // Agent of `kg` at `point` (world): finds the burning or hot cell whose flame column
    // holds the point and gives it the agent; none when no cell's column does.
    // `cooling_per_kg_m2`: heat taken per kg/m^2 counted (the agent's cooling power).
    AgentHit apply_agent(vec3 point, float kg, float cooling_per_kg_m2);
    // Agent that reached a surface's cells (base, tips or its hot fuel), kg, since the start.
    double agent_on_surface(std::uint32_t surface) const { return agent_on_surface_.at(surface); }

    // A surface's fire as a whole (a pan of oil under a blanket): every burning cell of it
    // knocked down; or every cell of it with fuel lit again (a rekindle; counted once).
    // Returns the cells changed.
    std::uint32_t knock_down_surface(std::uint32_t surface);
    std::uint32_t ignite_surface(std::uint32_t surface);
    bool surface_burning(std::uint32_t surface) const;
    // Every cell with fuel within `radius` of `centre` alight (a fireball); returns how many.
    std::uint32_t ignite_within(vec3 centre, float radius);

    // What a ray meets first within `max_distance` (the extinguisher's aim): the flames'
    // base, their tips, or none, and where.
    struct RayHit {
        AgentHit kind = AgentHit::none;
        vec3 point{0.0f};
        std::uint32_t cell = 0;
    };
    RayHit trace(vec3 origin, vec3 direction, float max_distance = 8.0f, float step = 0.05f) const;

    // Instructor controls.
    void escalate(float heat);  // every burning cell and its neighbours gain heat
    bool force_rekindle(std::uint32_t seed_index);  // re-lights a knocked-down cell (chosen from seed_index); false when none

    bool burning() const { return stats().burning > 0; }
    // No cell burns and none is hot enough to flare up again.
    bool out() const { return stats().burning == 0 && stats().glowing == 0; }
    const FireStats& stats() const;
    const FireParams& params() const { return params_; }

    // Cells, structure of arrays.
    std::size_t size() const { return centre_.size(); }
    std::span<const vec3> centres() const { return centre_; }
    std::span<const float> heat() const { return heat_; }
    std::span<const float> fuel() const { return fuel_; }
    float intensity(std::uint32_t cell) const;
    float flame_height(std::uint32_t cell) const;
    bool cell_burning(std::uint32_t cell) const { return burning_[cell] != 0; }
    FireClass cell_class(std::uint32_t cell) const { return class_[cell]; }
    float cell_area(std::uint32_t cell) const { return area_[cell]; }
    std::span<const BurnableSurface> surfaces() const { return surfaces_; }
    // The burning cells' bounds (empty when none burns); min > max when empty.
    Aabb burning_bounds() const;
    // The same over some surfaces only (`surfaces[s]`: surface s counts), and whether those
    // are out (nothing burns, nothing could flare up again): one fire among several.
    Aabb burning_bounds(const std::vector<bool>& surfaces) const;
    bool out(const std::vector<bool>& surfaces) const;
    std::uint32_t cell_surface(std::uint32_t cell) const { return surface_[cell]; }
    // Per surface, the box a particle must be in for apply_agent to find any of its cells --
    // their columns, from a little under the fuel up without bound (flames grow) -- whether
    // they burn now or not: a particle that never enters one cannot matter to the fire.
    std::span<const Aabb> agent_reach() const { return agent_reach_; }
    // A hash of every cell's state, for the session's state hash.
    std::uint64_t state_hash() const;

private:
    void build_cells();
    void build_neighbours();
    void knock_down(std::uint32_t cell);
    bool could_flare(std::uint32_t cell) const;  // not burning, but hot enough to light again by itself
    void refresh_stats() const;
    // Cells near a point through a uniform grid over the cells.
    template <class F>
    void for_cells_near(vec3 point, float radius, F&& f) const;

    std::vector<BurnableSurface> surfaces_;
    FireParams params_;
    // Per cell.
    std::vector<vec3> centre_;
    std::vector<float> area_, fuel_, fuel_start_, heat_, agent_, glow_s_, blanket_s_, incoming_;  // agent: kg/m^2 counted, decaying
    std::vector<std::uint8_t> burning_, knocked_;  // knocked: its flames were put out once
    std::vector<FireClass> class_;
    std::vector<std::uint32_t> surface_;
    std::vector<double> agent_on_surface_;
    std::vector<Aabb> agent_reach_;  // per surface
    std::vector<std::uint32_t> neighbour_start_, neighbours_;
    std::vector<float> neighbour_weight_;
    // The lookup grid (cells by bucket).
    float grid_size_ = 0.5f;
    vec3 grid_origin_{0.0f};
    glm::ivec2 grid_dims_{1};  // x, z
    std::vector<std::uint32_t> bucket_start_, bucket_cells_;
    // Counted when asked for after a change (agent lands particle by particle).
    mutable FireStats stats_;
    mutable bool stats_stale_ = true;
};

}  // namespace cave::training
