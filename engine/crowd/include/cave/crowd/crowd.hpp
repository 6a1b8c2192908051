#pragma once
// The crowd: agents over structure-of-arrays components, stepped as an engine system in
// four stages -- navigation (A* paths on the waypoint graph -> preferred velocities,
// shaped by emotion, fear and smoke), avoidance (ORCA against neighbours and walls),
// perception (who sees whom, fire and calming agents in view) and contagion (the
// appraisal events due in this step, emotion and fear updates, expressive movement).
//
// Coordinates: a vec2 is a point on the floor, (world x, world z).
// Determinism: each agent draws from its own PCG32 stream, every stage reads the state
// of the previous stage (or of the step's start) and writes only the agent's own slot,
// so results are bit-identical whatever the thread count. Appraisal events live in
// simulation time (each agent's next_appraisal), so 30, 60 and 120 Hz steps sample the
// same process.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "cave/core/job_system.hpp"
#include "cave/core/math.hpp"
#include "cave/core/rng.hpp"
#include "cave/crowd/emotion.hpp"
#include "cave/crowd/spatial_grid.hpp"
#include "cave/crowd/floors.hpp"
#include "cave/crowd/wall_grid.hpp"
#include "cave/crowd/waypoint_graph.hpp"

namespace cave {

class CrowdError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

enum class AgentKind : std::uint8_t {
    standing,  // static, in small groups facing each other (the paper's groups)
    walker,  // walks A* paths between destination nodes
    calming,  // a trainee or firefighter: unaffected, calms those who see it
};

struct AgentDesc {
    vec2 position{0.0f};
    vec2 heading{1.0f, 0.0f};  // facing direction (normalised on add)
    float radius = 0.25f;
    float free_speed = 1.34f;  // m/s, unimpeded walking speed
    float emotion = 0.0f;  // e
    float susceptibility = 0.5f;
    float fear = 0.0f;
    AgentKind kind = AgentKind::standing;
    // Walkers: the destination node to reach; none: the nearest reachable destination.
    std::optional<WaypointGraph::Node> destination;
    // Or a goal point: straight there when in clear sight, else along the graph to the node
    // nearest it, then to it.
    std::optional<vec2> goal;
    bool leaves_at_destination = false;  // an exit: the agent is evacuated on arrival
    std::int32_t group = -1;  // walkers with the same group number (>= 0) keep together
    // Pre-movement: a walker stands until the crowd's clock reaches this (s; the time it
    // takes to notice, decide and gather things before setting off, RiMEA's and ISO 20414's
    // pre-movement time). It can still be shoved.
    double start_at = 0.0;
};

// What the renderer's procedural mannequin reads (blended, never snapped).
struct ExpressiveMotion {
    float speed_scale = 1.0f;  // of the free speed
    float stride = 1.0f;  // relative stride length
    float head_pitch = 0.0f;  // radians, positive looks down
    float torso_pitch = 0.0f;  // radians, positive leans forward
    float arm_swing = 1.0f;  // relative amplitude
};

struct FireSource {
    vec2 position{0.0f};
    float intensity = 1.0f;
    float smoke_radius = 0.0f;  // smoke around it, extinction coefficient falling linearly to 0 there
    float smoke_extinction = 0.0f;  // K (1/m) at the fire
};

struct AvoidanceParams {
    bool enabled = true;  // off: agents move at their preferred velocity (static crowds, model tests)
    float neighbour_distance = 3.0f;
    std::uint32_t max_neighbours = 10;
    float time_horizon = 2.0f;
    float wall_time_horizon = 0.2f;
    float jitter = 0.1f;  // sideways noise on the preferred direction (tan of the angle), breaks jams
    // Personal space grows with walking speed: the radius avoidance and walls use is
    // radius x (standing_radius + (1 - standing_radius) x min(1, speed / free speed)) -- the
    // full radius at the free speed, the body's depth (0.15 m for a 0.25 m walker) at a
    // standstill. It is how queues pack as densely as real ones and a bottleneck passes more
    // people than a corridor's capacity (the generalized centrifugal force model's
    // speed-dependent semi-axis, Chraibi, Seyfried & Schadschneider 2010). 1: rigid discs.
    float standing_radius = 0.6f;
    float radius_growth_time = 0.15f;  // s from the standing to the walking radius (it shrinks at once)
    // Speed-spacing rule v <= (d - headway_length) / headway_time, d the distance to the
    // nearest person ahead in one's lane (lateral offset below headway_lane x the two radii)
    // walking the same way (within acos(headway_cone) of one's own direction): Weidmann's
    // own space requirement d = 0.36 m + 1.06 s x v, the form of Seyfried et al. 2005's
    // single-file fit. ORCA alone lets a dense crowd walking one way keep its free speed;
    // with it speed falls with density as Weidmann's data do. headway_time 0 turns it off.
    float headway_length = 0.36f;
    float headway_time = 1.06f;
    float headway_lane = 0.7f;
    float headway_cone = 0.9f;  // cos 26 degrees
};

// Panic (after Kim et al. 2012's stress mapping, as in Menge's StressGas) and herding
// (Helbing, Farkas & Vicsek 2000) at fear 1; linear in fear in between.
struct PanicParams {
    float speed_gain = 0.6f;  // preferred speed x (1 + gain * fear)
    float horizon_scale = 0.5f;  // time horizons x (1 - scale * fear)
    float radius_scale = 0.2f;  // personal margin (radius) x (1 - scale * fear)
    float herding = 0.5f;  // weight of the neighbours' mean direction at fear 1
    float panic_threshold = 0.5f;  // fear above which an agent counts as panicking
};

// Walking groups (friends, a family; after Moussaïd et al. 2010's observation that groups
// walk together and slow down for each other): a member further than `radius` from the
// group's centre turns towards it (weight `cohesion`, growing with the distance), a member
// that is ahead waits (speed x wait_speed) and one that is behind hurries (x catch_up_speed).
struct GroupParams {
    float radius = 1.5f;
    float cohesion = 0.6f;
    float wait_speed = 0.4f;
    float catch_up_speed = 1.2f;
};

// How a walker with no assigned way out picks one (issue 33): the nearest along the graph,
// or the quickest by estimated travel time -- the walk at its free speed plus the queue at
// the door, everyone bound there at `door_flow` persons per metre of door and second
// (SFPE's specific flow) -- looked at again every `reevaluate_s` by whoever is not yet
// through a door.
struct ExitChoiceParams {
    enum class Rule : std::uint8_t { nearest, travel_time } rule = Rule::nearest;
    double reevaluate_s = 5.0;
    float door_flow = 1.3f;
    // A way out in smoke closes (no walker chooses it; who is on the way replans): when the
    // fires' smoke (FireSource::smoke_radius) reaches this extinction coefficient K (1/m) at
    // it or at a door next to it; it opens again below 3/4 of it. 0: smoke closes nothing.
    float smoke_closes = 0.0f;
};

struct CrowdParams {
    EmotionParams emotion;
    ExitChoiceParams exit_choice;
    AvoidanceParams avoidance;
    PanicParams panic;
    GroupParams groups;
    float waypoint_reach = 0.6f;  // m: a waypoint counts as passed within this distance
    float arrive_distance = 0.3f;  // m from a goal point
    float destination_radius = 1.0f;  // m from a destination node
    float expressive_time = 0.5f;  // s, blend time constant of expressive motion
    // Index the walls (WallGrid) so each agent looks only at the walls near it. Off: every
    // query scans every wall -- the same results, bit for bit (what the tests compare).
    bool wall_grid = true;
    std::uint64_t seed = 1;
};

struct StageTimes {
    double navigation = 0, avoidance = 0, perception = 0, contagion = 0;  // ms, accumulated
};

class CrowdSystem {
public:
    explicit CrowdSystem(CrowdParams params = {});

    // Throws CrowdError naming the field for a non-finite position, a radius <= 0, a
    // negative speed, s outside [0, 1], e outside [-1, 1], fear outside [0, 1], or a walker
    // that cannot reach a destination. Returns the agent's id (stable across removals).
    std::uint32_t add_agent(const AgentDesc& desc);
    bool remove_agent(std::uint32_t id);
    // Places an agent (the trainee the game moves, an agent an instructor drags).
    void move_agent(std::uint32_t id, vec2 position, std::optional<vec2> heading = std::nullopt);
    void set_graph(WaypointGraph graph);  // replans every walker
    void add_wall(Wall w);  // walls added after walkers plan do not replan them (set_graph does)
    // A stair between two floors (floors.hpp): its strip's side walls and the two short
    // landings where walkers step from one floor onto the other are added with it. Throws
    // CrowdError for a stair with no width or length, or one not going up.
    std::size_t add_stair(Stair s);
    std::span<const Stair> stairs() const { return stairs_; }
    // A way out locked, or closed by fire or smoke (RiMEA's test 9 exit closure), or open
    // again: walkers on the way replan and no walker chooses a closed one (one assigned to
    // it goes to the nearest open one); with every way out closed they stay. Throws
    // CrowdError for a node the graph does not have.
    void close_destination(WaypointGraph::Node destination, bool closed = true);
    std::span<const WaypointGraph::Node> closed_destinations() const { return closed_; }
    void clear_walls();  // all but the stairs' own (which are theirs, not the caller's)
    std::size_t add_fire(FireSource f);
    void set_fire(std::size_t index, FireSource f) { fires_.at(index) = f; }

    void step(float dt, JobSystem* jobs = nullptr);

    // Reorders the agents' slots along the floor (the grid's cells), so neighbours sit
    // together in memory: call it every second or so in large crowds (it pays from ~10k
    // agents). Ids stay; slots change, so do not hold slot numbers across the call.
    void sort_spatially();

    // Component arrays (index = slot; ids()[slot] is the agent's id).
    std::size_t size() const { return position_.size(); }
    std::span<const std::uint32_t> ids() const { return id_; }
    std::span<const vec2> positions() const { return position_; }
    std::span<const vec2> velocities() const { return velocity_; }
    // Where each agent wanted to go in the last step (zero: standing, or before its pre-movement time).
    std::span<const vec2> preferred_velocities() const { return preferred_; }
    std::span<const vec2> headings() const { return heading_; }
    std::span<const float> radii() const { return radius_; }  // the walking radius
    // The radius avoidance used in the last step: the walking radius shrunk at low speed
    // (AvoidanceParams::standing_radius) and by panic.
    std::span<const float> personal_radii() const { return personal_radius_; }
    std::span<const float> emotions() const { return emotion_; }
    std::span<const float> fears() const { return fear_; }
    std::span<const ExpressiveMotion> expressive() const { return expressive_; }
    std::span<const AgentKind> kinds() const { return kind_; }
    bool active(std::size_t slot) const { return active_[slot] != 0; }
    bool arrived(std::size_t slot) const { return arrived_[slot] != 0; }
    double start_at(std::size_t slot) const { return start_at_[slot]; }
    std::optional<std::size_t> slot_of(std::uint32_t id) const;

    double time() const { return time_; }
    const CrowdParams& params() const { return params_; }
    CrowdParams& params() { return params_; }
    const WaypointGraph& graph() const { return graph_; }
    std::span<const Wall> walls() const { return walls_; }
    int floor(std::size_t slot) const { return floor_of(position_[slot]); }  // the floor an agent is on (floors.hpp)
    // How far above its floor an agent stands: partway up the rise on a stair's strip, else 0.
    float height_above_floor(std::size_t slot) const;
    std::span<const FireSource> fires() const { return fires_; }
    const StageTimes& stage_times() const { return stage_ms_; }
    void reset_stage_times() { stage_ms_ = {}; }
    std::uint64_t appraisals() const { return appraisals_; }
    std::uint64_t contagions() const { return contagions_; }

    // The smoke extinction coefficient K (1/m) at p, and the walking speed factor it
    // gives (FDS+Evac after Frantzich & Nilsson: 1 - 0.057 K / 0.706, at least 0.1).
    // The fires' own smoke (FireSource::smoke_radius), unless the smoke comes from outside.
    float smoke_extinction_at(vec2 p) const;
    // Smoke from outside the crowd (a smoke model's layers at each agent's head): with it
    // on, an agent walks slowed by the extinction last set for it, and the fires' own
    // smoke rule is not used. Set between steps; an agent's value stays until set again.
    void use_outside_smoke(bool on) { outside_smoke_on_ = on; }
    bool outside_smoke() const { return outside_smoke_on_; }
    void set_agent_smoke(std::size_t slot, float extinction) { outside_smoke_.at(slot) = std::max(0.0f, extinction); }
    static float smoke_speed_factor(float extinction);

    std::uint64_t state_hash() const;

private:
    // Calls f(vector&) on every per-agent component array (removal and reordering move
    // them all alike; a new component only needs adding here).
    template <class F>
    void for_each_component(F&& f) {
        f(id_), f(position_), f(velocity_), f(preferred_), f(heading_), f(radius_), f(personal_radius_), f(free_speed_);
        f(emotion_), f(susceptibility_), f(fear_), f(history_), f(rng_), f(next_appraisal_), f(kind_), f(active_), f(arrived_);
        f(leaves_), f(group_), f(group_index_), f(destination_), f(goal_), f(path_), f(path_cursor_), f(expressive_), f(outside_smoke_);
        f(start_at_), f(bound_);
    }
    void plan(std::size_t slot);
    const std::vector<float>& cost_to_go(WaypointGraph::Node destination);
    void navigate(std::size_t begin, std::size_t end);
    void update_group_centres();
    // Avoidance keeps at most this many nearest neighbours (the scenario reader refuses more);
    // the contact lists hold neighbours_kept() per agent, in the same layout avoidance writes.
    static constexpr std::size_t max_neighbours_kept = 32;
    std::size_t neighbours_kept() const { return std::min<std::size_t>(params_.avoidance.max_neighbours, max_neighbours_kept); }
    void update_personal_radius(std::size_t slot, float dt);
    void avoid_and_move(std::size_t begin, std::size_t end, float dt);  // ranks [begin, end)
    void move(std::size_t slot, vec2 velocity, float dt);
    // One contact pass over ranks [begin, end), `from` -> `to`; whether it pushed anyone.
    bool separate(std::size_t begin, std::size_t end, std::span<const vec2> from, std::span<vec2> to) const;
    vec2 out_of_walls(vec2 p, float radius) const;
    // The walls, indexed once they stop changing (each step, each plan); queries scan them all
    // while the index is out of date.
    void index_walls();
    template <class Fn>
    void for_walls_near(vec2 p, float radius, Fn&& fn) const;  // fn(wall) for a superset of those within radius, in index order
    template <class Stop>
    bool any_wall_near_segment(vec2 from, vec2 to, float clearance, Stop&& stop) const;
    void perceive(std::size_t begin, std::size_t end, double t_end);
    void appraise(std::size_t begin, std::size_t end, float dt);
    // Whether `observer` sees `target`: within `range`, inside its view cone, no wall between.
    bool sees(std::size_t observer, vec2 target, float range) const;
    void build_grid();
    bool visible(vec2 from, vec2 to, float clearance) const;
    struct PathPoint;
    bool in_clear_sight(vec2 from, const PathPoint& w, vec2 aim, float radius) const;
    std::optional<std::uint32_t> pick_witness(std::size_t observer);
    double next_lapse(std::size_t slot);

    CrowdParams params_;
    WaypointGraph graph_;
    std::vector<Wall> walls_;
    WallGrid wall_grid_;
    bool walls_indexed_ = false;  // wall_grid_ lists walls_ as they are now
    std::vector<Stair> stairs_;
    void change_floor(std::size_t i);  // onto the other floor when through a stair's head
    void add_stair_walls(const Stair& s);
    const Stair* stair_under(vec2 p) const;  // the stair whose strip p is on (on its lower floor), if any
    float stair_speed(std::size_t i, vec2 direction, float speed) const;  // on a stair: its speed
    // Persons/m^2 in the half disc ahead of p (along `direction`) on stair s's strip, agent `self` not counted.
    float stair_density(vec2 p, std::size_t self, const Stair& s, vec2 direction) const;
    std::vector<FireSource> fires_;
    std::vector<std::pair<WaypointGraph::Node, std::vector<float>>> cost_to_go_;  // per destination, cached
    std::vector<WaypointGraph::Node> closed_;  // ways out closed
    std::vector<WaypointGraph::Node> smoked_;  // those of them closed by smoke (which smoke may open again)
    void close_exits_in_smoke();
    float smoke_at_exit(WaypointGraph::Node destination) const;
    std::vector<std::optional<WaypointGraph::Node>> bound_;  // the way out each walker is bound for
    double next_exit_review_ = 0.0;
    float exit_width(WaypointGraph::Node destination) const;  // its widest door (portal next to it), m
    const std::vector<WaypointGraph::Node>& doors_next_to(WaypointGraph::Node destination) const;  // its portals
    mutable std::vector<std::pair<WaypointGraph::Node, std::vector<WaypointGraph::Node>>> doors_next_to_;  // cached, per destination
    double queue_s(WaypointGraph::Node destination, std::size_t except) const;
    double time_ = 0.0;
    std::uint32_t next_id_ = 0;

    // Components.
    std::vector<std::uint32_t> id_;
    std::vector<vec2> position_, velocity_, preferred_, heading_;
    std::vector<float> radius_, personal_radius_, free_speed_, emotion_, susceptibility_, fear_, history_;
    std::vector<float> outside_smoke_;  // extinction (1/m) at the agent's head, from outside
    bool outside_smoke_on_ = false;
    std::vector<double> next_appraisal_;
    std::vector<double> start_at_;  // pre-movement: when each walker sets off
    bool any_start_at_ = false;
    std::vector<Pcg32> rng_;
    std::vector<AgentKind> kind_;
    std::vector<std::uint8_t> active_, arrived_, leaves_;
    std::vector<std::int32_t> group_;  // the agent's group number, -1 none
    std::vector<std::int32_t> group_index_;  // its dense index into group_centre_, -1 none
    std::vector<std::int32_t> group_numbers_;  // dense index -> group number
    std::vector<vec2> group_centre_;  // per step: the mean position of each group's walkers
    std::vector<std::uint32_t> group_count_;
    std::vector<std::optional<WaypointGraph::Node>> destination_;
    std::vector<std::optional<vec2>> goal_;
    // A planned waypoint: a point (a == b) or a portal's opening from a to b.
    struct PathPoint {
        vec2 a, b;
    };
    std::vector<std::vector<PathPoint>> path_;  // the planned waypoints, then the goal
    std::vector<std::uint32_t> path_cursor_;
    std::vector<ExpressiveMotion> expressive_;

    // Per-step scratch (sized with the agents; nothing allocated per step once grown).
    static constexpr std::size_t max_events_per_step = 4;
    std::vector<vec2> grid_points_;
    std::vector<vec2> ranked_velocity_;  // velocity and effective radius in the grid's cell order
    std::vector<float> ranked_radius_;
    std::vector<std::uint32_t> contact_rank_;  // by rank: the neighbours avoidance considered (max_neighbours each)
    std::vector<std::uint8_t> contact_count_;
    std::vector<vec2> separated_;  // by slot: positions between the two overlap passes
    std::vector<float> emotion_before_, fear_before_;
    std::vector<std::array<std::uint32_t, max_events_per_step>> witness_;
    std::vector<std::uint8_t> witness_count_;
    std::vector<float> fear_drive_;  // d(fear)/dt from fire and calming agents in view
    std::vector<std::uint32_t> calming_slots_;
    SpatialGrid grid_;
    float grid_margin_ = 0.0f;  // how far anyone moved since the grid was built
    StageTimes stage_ms_;
    std::uint64_t appraisals_ = 0, contagions_ = 0;
    std::vector<std::uint32_t> appraisal_count_, contagion_count_;  // per agent, summed after the stage
    std::vector<std::uint32_t> slot_of_id_;  // id -> slot, UINT32_MAX once removed
};

}  // namespace cave
