#include "cave/crowd/crowd.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "cave/core/hash.hpp"
#include "cave/core/lanes.hpp"
#include "cave/crowd/nearest_neighbours.hpp"
#include "cave/crowd/orca.hpp"
#include "cave/crowd/segment_geometry.hpp"

namespace cave {

namespace {

constexpr std::uint32_t no_slot = std::numeric_limits<std::uint32_t>::max();
// Chunk sizes: avoidance is ~0.4 us per agent, the other stages a few ns -- they only pay
// for waking the workers in big chunks.
constexpr std::size_t avoidance_grain = 256;
constexpr std::size_t light_grain = 4096;
constexpr float pi = 3.14159265358979f;

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

bool finite(vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
float length_sq(vec2 v) { return v.x * v.x + v.y * v.y; }
// An implicit-Euler blend factor: approaches a target with time constant tau, stable for
// any dt, and uses no libm call whose last bit could differ between platforms.
float blend_factor(float dt, float tau) { return tau > 0.0f ? 1.0f - 1.0f / (1.0f + dt / tau) : 1.0f; }

template <class Fn>
void for_range(JobSystem* jobs, std::size_t n, std::size_t grain, Fn&& fn) {
    if (jobs && n > grain) jobs->parallel_for(0, n, grain, [&](std::size_t b, std::size_t e) { fn(b, e); });
    else fn(std::size_t{0}, n);
}

template <class T>
void swap_pop(std::vector<T>& v, std::size_t slot) {
    if (slot + 1 != v.size()) v[slot] = std::move(v.back());
    v.pop_back();
}

// v[k] = old v[order[k]] (order is a permutation of v's slots).
template <class T>
void permute(std::vector<T>& v, std::span<const std::uint32_t> order) {
    std::vector<T> sorted;
    sorted.reserve(v.size());
    for (std::uint32_t from : order) sorted.push_back(std::move(v[from]));
    v.swap(sorted);
}

// Paths are copied, not moved: fresh allocations in the new slot order lie in the heap
// in that order, so the navigation stage reads them front to back.
template <class T>
void permute(std::vector<std::vector<T>>& v, std::span<const std::uint32_t> order) {
    std::vector<std::vector<T>> sorted;
    sorted.reserve(v.size());
    for (std::uint32_t from : order) sorted.push_back(v[from]);
    v.swap(sorted);
}

// Expressive body movement targets for an emotion e and a fear f. Directions follow the
// gait studies the paper's animation corpora show (Roether et al. 2009: sad walking is
// slower with the head lowered and less arm swing, happy walking faster with larger
// swing); fear lengthens the stride, leans the torso into the flight and swings the arms.
ExpressiveMotion expressive_target(float e, float f) {
    const float happy = std::max(e, 0.0f), sad = std::max(-e, 0.0f);
    ExpressiveMotion m;
    m.speed_scale = 1.0f + 0.10f * happy - 0.15f * sad;
    m.stride = 1.0f + 0.10f * happy - 0.15f * sad + 0.20f * f;
    m.head_pitch = 0.35f * sad - 0.10f * happy;
    m.torso_pitch = 0.15f * sad + 0.25f * f;
    m.arm_swing = 1.0f + 0.30f * happy - 0.40f * sad + 0.50f * f;
    return m;
}

// Walkers keep this far (beyond their radius) from a portal's ends.
constexpr float portal_margin = 0.05f;

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// Where an agent at p (radius r) heads for at a waypoint from a to b: the point itself when
// a == b; for a portal, the point of its opening (shrunk by the body's radius and a margin
// at each end) where the straight line towards `toward` (the next waypoint's middle)
// crosses it -- or, when that line does not cross the portal, the point of the opening
// nearest the agent. So a crowd funnelling into a door spreads over its width, and someone
// beside the door steps straight in.
vec2 aim_point(vec2 a, vec2 b, vec2 p, float r, std::optional<vec2> toward) {
    if (a == b) return a;
    const vec2 ab = b - a;
    const float len = std::sqrt(length_sq(ab));
    const vec2 u = ab / len;
    const float keep = r + portal_margin;
    if (len <= 2.0f * keep) return 0.5f * (a + b);
    const vec2 pa = p - a;
    float s = pa.x * u.x + pa.y * u.y;
    if (toward) {
        const float side_p = cross2(u, pa), side_q = cross2(u, *toward - a);
        if (side_p * side_q < 0.0f) {
            const vec2 pq = *toward - p;
            s += (pq.x * u.x + pq.y * u.y) * (side_p / (side_p - side_q));
        }
    }
    return a + std::clamp(s, keep, len - keep) * u;
}

// Whether an agent at p has gone through the portal from a to b: it is on the side of
// `next` (the next waypoint's middle) -- or on the portal's line itself, where its aim point
// on the opening may be where it stands (pressed against a jamb): it would head nowhere.
bool through_portal(vec2 a, vec2 b, vec2 p, vec2 next) {
    const vec2 u = b - a;
    const float side_q = cross2(u, next - a);
    return side_q != 0.0f && cross2(u, p - a) * side_q >= 0.0f;
}

// Headway's distance: how far ahead along `preferred` (of length preferred_speed, inverse
// inv_speed) the nearest of the others is that is in my lane (lateral offset under
// lane_factor x our two radii) and walking within acos(cone) of my direction; infinity if
// nobody is. The minimum over the qualifying ones, four at a time: whether a neighbour is
// ahead is a coin toss, and a branch per neighbour cost more than these few products.
float headway_distance(const orca::Others& others, vec2 p, float radius, vec2 preferred, float preferred_speed, float inv_speed, float lane_factor,
                       float cone) {
    using lanes::Floats;
    using lanes::Ints;
    const float inf = std::numeric_limits<float>::infinity();
    const float cone_term = cone * cone * preferred_speed * preferred_speed;
    Floats front = Floats{} + inf;
    for (std::size_t first = 0; first < others.size(); first += lanes::width) {
        const Floats rx = others.lanes_of<Floats>(others.x(), first) - p.x, ry = others.lanes_of<Floats>(others.y(), first) - p.y;
        const Floats vx = others.lanes_of<Floats>(others.vx(), first), vy = others.lanes_of<Floats>(others.vy(), first);
        const Floats along = (rx * preferred.x + ry * preferred.y) * inv_speed;
        const Floats lateral = lanes::abs(rx * preferred.y - ry * preferred.x) * inv_speed;
        const Floats lane = lane_factor * (radius + others.lanes_of<Floats>(others.radius(), first));
        const Floats ahead_speed = vx * preferred.x + vy * preferred.y;  // x |preferred|
        // Within acos(cone) of my direction, without a square root. (Lanes past the end
        // repeat the last neighbour: they change no minimum.)
        const Ints walking_my_way = (ahead_speed > 0.0f) & (ahead_speed * ahead_speed > cone_term * (vx * vx + vy * vy));
        const Ints ahead = (along > 0.0f) & (lateral < lane) & walking_my_way;
        front = lanes::select(ahead & (along < front), along, front);
    }
    float nearest = inf;
    for (int l = 0; l < lanes::width; ++l) nearest = std::min(nearest, front[l]);
    return nearest;
}

}  // namespace

CrowdSystem::CrowdSystem(CrowdParams params) : params_(params) {}

std::uint32_t CrowdSystem::add_agent(const AgentDesc& d) {
    const std::string who = "crowd agent " + std::to_string(next_id_) + ": ";
    if (!finite(d.position)) throw CrowdError(who + "position is not finite");
    if (!finite(d.heading)) throw CrowdError(who + "heading is not finite");
    if (d.goal && !finite(*d.goal)) throw CrowdError(who + "goal is not finite");
    if (!(d.radius > 0.0f) || !std::isfinite(d.radius)) throw CrowdError(who + "radius must be > 0");
    if (!(d.free_speed >= 0.0f) || !std::isfinite(d.free_speed)) throw CrowdError(who + "free speed must be >= 0");
    if (!(d.susceptibility >= 0.0f && d.susceptibility <= 1.0f)) throw CrowdError(who + "susceptibility must be in [0, 1]");
    if (!(d.emotion >= -1.0f && d.emotion <= 1.0f)) throw CrowdError(who + "emotion must be in [-1, 1]");
    if (!(d.fear >= 0.0f && d.fear <= 1.0f)) throw CrowdError(who + "fear must be in [0, 1]");
    if (!(d.start_at >= 0.0) || !std::isfinite(d.start_at)) throw CrowdError(who + "pre-movement time must be >= 0 s");

    const std::uint32_t id = next_id_;
    const std::size_t slot = size();
    id_.push_back(id);
    position_.push_back(d.position);
    velocity_.push_back(vec2{0.0f});
    preferred_.push_back(vec2{0.0f});
    heading_.push_back(length_sq(d.heading) > 0.0f ? glm::normalize(d.heading) : vec2{1.0f, 0.0f});
    radius_.push_back(d.radius);
    personal_radius_.push_back(d.radius * params_.avoidance.standing_radius);  // at rest
    free_speed_.push_back(d.free_speed);
    const bool calming = d.kind == AgentKind::calming;
    emotion_.push_back(d.emotion);
    susceptibility_.push_back(calming ? 0.0f : d.susceptibility);
    fear_.push_back(calming ? 0.0f : d.fear);
    history_.push_back(0.0f);
    std::uint64_t s = params_.seed ^ (0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(id) + 1));
    rng_.emplace_back(splitmix64(s), id);  // one PCG stream per agent id, seeded apart
    next_appraisal_.push_back(0.0);
    start_at_.push_back(d.start_at);
    bound_.push_back(std::nullopt);
    any_start_at_ = any_start_at_ || d.start_at > 0.0;
    kind_.push_back(d.kind);
    active_.push_back(1);
    arrived_.push_back(0);
    leaves_.push_back(d.leaves_at_destination ? 1 : 0);
    group_.push_back(d.group);
    std::int32_t group_index = -1;
    if (d.group >= 0) {
        const auto found = std::find(group_numbers_.begin(), group_numbers_.end(), d.group);
        group_index = static_cast<std::int32_t>(found - group_numbers_.begin());
        if (found == group_numbers_.end()) group_numbers_.push_back(d.group);
    }
    group_index_.push_back(group_index);
    destination_.push_back(d.destination);
    goal_.push_back(d.goal);
    path_.emplace_back();
    path_cursor_.push_back(0);
    expressive_.push_back(expressive_target(d.emotion, d.fear));
    outside_smoke_.push_back(0.0f);
    slot_of_id_.push_back(static_cast<std::uint32_t>(slot));
    ++next_id_;

    // The first appraisal: a whole lapse away for the Poisson clock (memoryless, so this is
    // its stationary state); a uniform phase for fixed lapses, so clocks are not in step.
    const float t = params_.emotion.immunity;
    if (calming) next_appraisal_[slot] = std::numeric_limits<double>::infinity();
    else if (params_.emotion.timer == AppraisalTimer::fixed) next_appraisal_[slot] = time_ + static_cast<double>(t) * rng_[slot].uniform_double();
    else next_appraisal_[slot] = time_ + next_lapse(slot);

    if (d.kind == AgentKind::walker) {
        try {
            plan(slot);
        } catch (...) {
            remove_agent(id);
            throw;
        }
    }
    return id;
}

std::optional<std::size_t> CrowdSystem::slot_of(std::uint32_t id) const {
    if (id >= slot_of_id_.size() || slot_of_id_[id] == no_slot) return std::nullopt;
    return slot_of_id_[id];
}

bool CrowdSystem::remove_agent(std::uint32_t id) {
    const auto found = slot_of(id);
    if (!found) return false;
    const std::size_t slot = *found;
    const std::uint32_t moved_id = id_.back();
    for_each_component([&](auto& component) { swap_pop(component, slot); });
    slot_of_id_[moved_id] = static_cast<std::uint32_t>(slot);
    slot_of_id_[id] = no_slot;
    return true;
}

void CrowdSystem::sort_spatially() {
    // Active agents in the order of the grid's cells (row by row), then the inactive ones in
    // slot order: a deterministic permutation, so the state stays the same on every thread count.
    const std::size_t n = size();
    build_grid();
    std::vector<std::uint32_t> order(grid_.order().begin(), grid_.order().end());
    for (std::size_t i = 0; i < n; ++i)
        if (!active_[i]) order.push_back(static_cast<std::uint32_t>(i));
    for_each_component([&](auto& component) { permute(component, order); });
    for (std::size_t slot = 0; slot < n; ++slot) slot_of_id_[id_[slot]] = static_cast<std::uint32_t>(slot);
    calming_slots_.clear();  // rebuilt by the next step
}

void CrowdSystem::move_agent(std::uint32_t id, vec2 position, std::optional<vec2> heading) {
    const auto slot = slot_of(id);
    if (!slot) throw CrowdError("crowd agent " + std::to_string(id) + " does not exist");
    if (!finite(position)) throw CrowdError("crowd agent " + std::to_string(id) + ": position is not finite");
    position_[*slot] = position;
    if (heading && finite(*heading) && length_sq(*heading) > 0.0f) heading_[*slot] = glm::normalize(*heading);
}

void CrowdSystem::set_graph(WaypointGraph graph) {
    graph_ = std::move(graph);
    cost_to_go_.clear();
    doors_next_to_.clear();
    for (std::size_t i = 0; i < size(); ++i)
        if (kind_[i] == AgentKind::walker && active_[i]) plan(i);
}

const std::vector<WaypointGraph::Node>& CrowdSystem::doors_next_to(WaypointGraph::Node d) const {
    for (const auto& [node, doors] : doors_next_to_)
        if (node == d) return doors;
    std::vector<WaypointGraph::Node> doors;
    for (const auto& [a, b] : graph_.edge_list()) {
        const WaypointGraph::Node other = a == d ? b : b == d ? a : d;
        if (other != d && graph_.is_portal(other)) doors.push_back(other);
    }
    doors_next_to_.emplace_back(d, std::move(doors));
    return doors_next_to_.back().second;
}

float CrowdSystem::exit_width(WaypointGraph::Node d) const {
    float width = 0.0f;
    for (const WaypointGraph::Node door : doors_next_to(d)) width = std::max(width, std::sqrt(length_sq(graph_.end_b(door) - graph_.end_a(door))));
    return width > 0.0f ? width : 1.0f;  // no door before it: a metre
}

double CrowdSystem::queue_s(WaypointGraph::Node d, std::size_t except) const {
    std::size_t bound = 0;
    for (std::size_t i = 0; i < size(); ++i)
        if (i != except && active_[i] && !arrived_[i] && bound_[i] == d) ++bound;
    return static_cast<double>(bound) / (static_cast<double>(params_.exit_choice.door_flow) * static_cast<double>(exit_width(d)));
}

void CrowdSystem::close_destination(WaypointGraph::Node d, bool closed) {
    if (d >= graph_.node_count()) throw CrowdError("close_destination: " + std::to_string(d) + " is not a waypoint");
    const auto it = std::find(closed_.begin(), closed_.end(), d);
    if (closed == (it != closed_.end())) return;
    if (closed) closed_.push_back(d);
    else closed_.erase(it);
    // Who is still on the way to it replans (a way out that shut is no longer chosen; one
    // that opened may be nearer): not who is through its door already, on the last leg.
    const vec2 at = graph_.end_a(d);
    // On the last leg, a walker is through the last door unless its straight walk to the way
    // out still crosses a door next to it (one that set off with the way out in sight, its
    // path that one point, has not gone through yet).
    const auto still_inside = [&](std::size_t i) {
        for (const WaypointGraph::Node door : doors_next_to(d))
            if (segment::cross_each_other(position_[i], at, graph_.end_a(door), graph_.end_b(door))) return true;
        return false;
    };
    for (std::size_t i = 0; i < size(); ++i) {
        if (kind_[i] != AgentKind::walker || !active_[i] || arrived_[i] || goal_[i] || path_[i].empty()) continue;
        if (closed && path_[i].back().a != at) continue;  // bound elsewhere
        if (path_cursor_[i] + 1 >= path_[i].size() && !(closed && still_inside(i))) continue;  // through the last door
        plan(i);
    }
}

float CrowdSystem::smoke_at_exit(WaypointGraph::Node d) const {
    // At the way out, and at the middle of every door (portal) next to it.
    float k = smoke_extinction_at(graph_.position(d));
    for (const WaypointGraph::Node door : doors_next_to(d)) k = std::max(k, smoke_extinction_at(graph_.position(door)));
    return k;
}

void CrowdSystem::close_exits_in_smoke() {
    const float limit = params_.exit_choice.smoke_closes;
    for (WaypointGraph::Node d : graph_.destinations()) {
        const float k = smoke_at_exit(d);
        const auto smoked = std::find(smoked_.begin(), smoked_.end(), d);
        const bool closed = std::find(closed_.begin(), closed_.end(), d) != closed_.end();
        if (k >= limit && !closed) {
            if (smoked == smoked_.end()) smoked_.push_back(d);
            close_destination(d, true);
        } else if (k < 0.75f * limit && smoked != smoked_.end()) {
            smoked_.erase(smoked);
            close_destination(d, false);
        }
    }
}

void CrowdSystem::add_wall(Wall w) {
    if (!finite(w.a) || !finite(w.b)) throw CrowdError("wall " + std::to_string(walls_.size()) + ": end point is not finite");
    walls_.push_back(w);
    walls_indexed_ = false;
}

void CrowdSystem::index_walls() {
    if (walls_indexed_ || !params_.wall_grid) return;
    wall_grid_.build(walls_);
    walls_indexed_ = true;
}

template <class Fn>
void CrowdSystem::for_walls_near(vec2 p, float radius, Fn&& fn) const {
    if (walls_.empty()) return;
    WallGrid::Candidates near;
    if (walls_indexed_ && params_.wall_grid)
        if (const auto n = wall_grid_.near_point(p, radius, near)) {
            for (std::size_t k = 0; k < *n; ++k) fn(walls_[near[k]]);
            return;
        }
    for (const Wall& w : walls_) fn(w);
}

template <class Stop>
bool CrowdSystem::any_wall_near_segment(vec2 from, vec2 to, float clearance, Stop&& stop) const {
    if (walls_indexed_ && params_.wall_grid)
        return wall_grid_.any_near_segment(from, to, clearance, [&](std::uint32_t k) { return stop(walls_[k]); });
    return std::any_of(walls_.begin(), walls_.end(), stop);
}

namespace {
constexpr float landing_m = 1.0f;  // the short landing past a stair's head where a walker steps onto the other floor
}  // namespace

std::size_t CrowdSystem::add_stair(Stair s) {
    const vec2 foot = 0.5f * (s.foot_a + s.foot_b), head = 0.5f * (s.head_a + s.head_b);
    s.plan_length = std::sqrt(length_sq(head - foot));
    const float width = std::sqrt(std::min(length_sq(s.foot_b - s.foot_a), length_sq(s.head_b - s.head_a)));
    const std::string who = "stair \"" + s.name + "\": ";
    if (!(s.plan_length > 0.5f)) throw CrowdError(who + "its foot and head lines must be apart");
    if (!(width > 0.4f)) throw CrowdError(who + "it must be wider than 0.4 m at both ends");
    if (s.upper_floor <= floor_of(foot) || floor_of(head) != floor_of(foot))
        throw CrowdError(who + "it must go up, from its foot on the lower floor");
    if (!(s.rise_m > 0.0f) || !(s.speed_up > 0.0f) || !(s.speed_down > 0.0f)) throw CrowdError(who + "its rise and speeds must be positive");
    if (segment::cross_each_other(s.foot_a, s.head_a, s.foot_b, s.head_b)) std::swap(s.head_a, s.head_b);  // the sides, not the diagonals
    s.origin = foot;
    s.along = (head - foot) / s.plan_length;
    s.across = {-s.along.y, s.along.x};
    s.half_width = 0.5f * width;
    s.slope_length = std::sqrt(s.plan_length * s.plan_length + s.rise_m * s.rise_m);
    add_stair_walls(s);
    stairs_.push_back(std::move(s));
    return stairs_.size() - 1;
}

void CrowdSystem::add_stair_walls(const Stair& s) {
    // The strip's sides on the lower floor, on past the head to a closed landing; on the upper
    // floor the same landing's sides and back on the stair's side of the head line.
    const vec2 past = s.along * landing_m;
    add_wall({s.foot_a, s.head_a + past});
    add_wall({s.foot_b, s.head_b + past});
    add_wall({s.head_a + past, s.head_b + past});
    const vec2 up_a = on_floor(plan_of(s.head_a), s.upper_floor), up_b = on_floor(plan_of(s.head_b), s.upper_floor);
    add_wall({up_a, up_a - past});
    add_wall({up_b, up_b - past});
    add_wall({up_a - past, up_b - past});
}

void CrowdSystem::clear_walls() {
    walls_.clear();
    walls_indexed_ = false;
    for (const Stair& s : stairs_) add_stair_walls(s);
}

void CrowdSystem::change_floor(std::size_t i) {
    // Past a stair's head on its lower floor: onto the upper floor's landing; into the
    // landing on the upper floor's stair side: onto the top of the stair below -- for a
    // walker whose way goes on on that floor (someone shoved into the landing stays).
    const vec2 p = position_[i];
    const auto& path = path_[i];
    const std::uint32_t cursor = path_cursor_[i];
    if (cursor + 1 >= path.size()) return;
    const int going_to = floor_of(path[cursor + 1].a);
    if (going_to == floor_of(p)) return;
    for (const Stair& s : stairs_) {
        const int lower = floor_of(s.origin), here = floor_of(p);
        if (here == lower && going_to == s.upper_floor) {
            const float a = s.along_of(p);
            if (a > s.plan_length && a <= s.plan_length + landing_m && s.across_of(p) <= s.half_width) {
                position_[i] = on_floor(plan_of(p), s.upper_floor);
                return;
            }
        } else if (here == s.upper_floor && going_to == lower) {
            const vec2 below = onto_floor_of(p, s.origin);
            const float a = s.along_of(below);
            if (a < s.plan_length && a >= s.plan_length - landing_m && s.across_of(below) <= s.half_width) {
                position_[i] = below;
                return;
            }
        }
    }
}

const Stair* CrowdSystem::stair_under(vec2 p) const {
    for (const Stair& s : stairs_) {
        if (floor_of(p) != floor_of(s.origin)) continue;
        const float a = s.along_of(p);
        if (a >= 0.0f && a <= s.plan_length && s.across_of(p) <= s.half_width) return &s;
    }
    return nullptr;
}

namespace {
constexpr float stair_density_radius = 1.0f;  // m: the disc a stair walker's crowd density is counted in

// The area of a disc of radius r whose centre is `across` off the middle of a band of half
// width h, inside the band: its chords summed over 32 strips across the band's part of it
// (square roots only: no libm call whose last bit could differ between platforms).
float disc_in_band(float r, float across, float h) {
    const float low = std::max(across - r, -h), high = std::min(across + r, h);
    constexpr int strips = 32;
    const float width = (high - low) / static_cast<float>(strips);
    float area = 0.0f;
    for (int k = 0; k < strips; ++k) {
        const float x = low + (static_cast<float>(k) + 0.5f) * width - across;
        area += 2.0f * std::sqrt(std::max(0.0f, r * r - x * x)) * width;
    }
    return std::max(area, 0.1f * pi * r * r);
}
}  // namespace

float CrowdSystem::stair_density(vec2 p, std::size_t self, const Stair& s, vec2 direction) const {
    // The people ahead in the half disc before p (the grid holds the step's start positions,
    // where navigation reads them) over that half disc's area on the stair's strip: the
    // density a walker walks into. Not those behind -- a queue waiting at the stair's entry
    // must not slow the one stepping off it, or a packed stair never drains.
    std::uint32_t ahead = 0;
    grid_.for_each_within(p, stair_density_radius, [&](std::uint32_t j) {
        const vec2 d = position_[j] - p;
        if (j != self && d.x * direction.x + d.y * direction.y > 0.0f) ++ahead;
    });
    return static_cast<float>(ahead) / (0.5f * disc_in_band(stair_density_radius, s.across_of(p), s.half_width));
}

float CrowdSystem::stair_speed(std::size_t i, vec2 direction, float speed) const {
    // On a stair's strip: no faster than the stair's speed up or down along its slope -- in
    // plan slower still -- nor, in a crowd (SFPE's relation holds above 0.54 persons/m^2),
    // than k (1 - 0.266 D). And in the metre before a stair's entry, on the way onto it, no
    // faster than that either, D counted on the stair ahead: a crowd queues at the entry
    // rather than packing the stair beyond what it carries.
    const vec2 p = position_[i];
    const auto crowd_cap = [&](const Stair& s, vec2 at, float limit) {
        if (s.density_k <= 0.0f) return limit;
        const float density = stair_density(at, i, s, direction);
        return density > 0.54f ? std::min(limit, std::max(0.0f, s.density_k * (1.0f - 0.266f * density))) : limit;
    };
    if (const Stair* s = stair_under(p)) {
        const bool up = direction.x * s->along.x + direction.y * s->along.y >= 0.0f;
        return std::min(speed, crowd_cap(*s, p, up ? s->speed_up : s->speed_down)) * s->plan_length / s->slope_length;
    }
    constexpr float approach_m = 1.0f;
    for (const Stair& s : stairs_) {
        const bool up = direction.x * s.along.x + direction.y * s.along.y >= 0.0f;
        if (up && floor_of(p) == floor_of(s.origin)) {  // before its foot, on its floor
            const float a = s.along_of(p);
            if (a < 0.0f && a >= -approach_m && s.across_of(p) <= s.half_width) return crowd_cap(s, p, speed);
        } else if (!up && floor_of(p) == s.upper_floor) {  // before its head, on the floor above: D on the stair's top below
            const vec2 below = onto_floor_of(p, s.origin);
            const float a = s.along_of(below);
            if (a >= s.plan_length && a <= s.plan_length + approach_m && s.across_of(below) <= s.half_width) return crowd_cap(s, below, speed);
        }
    }
    return speed;
}

float CrowdSystem::height_above_floor(std::size_t slot) const {
    const Stair* s = stair_under(position_[slot]);
    return s ? s->rise_m * s->along_of(position_[slot]) / s->plan_length : 0.0f;
}

std::size_t CrowdSystem::add_fire(FireSource f) {
    if (!finite(f.position) || !std::isfinite(f.intensity) || f.intensity < 0.0f)
        throw CrowdError("fire " + std::to_string(fires_.size()) + ": position must be finite and intensity >= 0");
    if (!(f.smoke_radius >= 0.0f) || !(f.smoke_extinction >= 0.0f))
        throw CrowdError("fire " + std::to_string(fires_.size()) + ": smoke radius and extinction must be >= 0");
    fires_.push_back(f);
    return fires_.size() - 1;
}

const std::vector<float>& CrowdSystem::cost_to_go(WaypointGraph::Node destination) {
    for (auto& [node, costs] : cost_to_go_)
        if (node == destination) return costs;
    cost_to_go_.emplace_back(destination, graph_.costs_to(destination));
    return cost_to_go_.back().second;
}

void CrowdSystem::plan(std::size_t slot) {
    const std::string who = "crowd agent " + std::to_string(id_[slot]) + ": ";
    const vec2 p = position_[slot];
    index_walls();
    path_cursor_[slot] = 0;
    arrived_[slot] = 0;
    // A goal point in clear sight: walk straight there (open areas need no graph).
    if (goal_[slot] && visible(p, *goal_[slot], radius_[slot])) {
        path_[slot].assign(1, PathPoint{*goal_[slot], *goal_[slot]});
        return;
    }
    if (graph_.node_count() == 0) throw CrowdError(who + "a walker needs a waypoint graph (or a goal in clear sight)");
    std::vector<WaypointGraph::Node> candidates;
    const auto closed = [&](WaypointGraph::Node d) { return std::find(closed_.begin(), closed_.end(), d) != closed_.end(); };
    if (goal_[slot] && !destination_[slot]) {
        candidates.push_back(*graph_.nearest(*goal_[slot]));  // through the graph to the node nearest the goal
    } else if (destination_[slot] && !closed(*destination_[slot])) {
        if (*destination_[slot] >= graph_.node_count())
            throw CrowdError(who + "destination " + std::to_string(*destination_[slot]) + " is not a waypoint");
        candidates.push_back(*destination_[slot]);
    } else {
        // The nearest exit (an assigned one that is closed: the nearest open one instead).
        for (WaypointGraph::Node d : graph_.destinations())
            if (!closed(d)) candidates.push_back(d);
        if (candidates.empty() && !closed_.empty()) {
            path_[slot].clear();  // every way out closed: it stays where it is
            return;
        }
    }
    // Enter the graph where the whole trip is shortest: the straight walk to a node in clear
    // sight plus that node's cost to go (not merely the nearest node, which may lie behind
    // the agent or on the far side of a wall). No node in sight: the nearest node, which must
    // lead to a destination -- a graph whose destinations cannot be reached is an error.
    float best_total = std::numeric_limits<float>::infinity();
    std::optional<WaypointGraph::Node> best_start, best_destination;
    // By travel time: the queue at the door as the metres this walker would cover meanwhile.
    const bool by_time = params_.exit_choice.rule == ExitChoiceParams::Rule::travel_time && candidates.size() > 1;
    for (WaypointGraph::Node d : candidates) {
        const std::vector<float>& to_go = cost_to_go(d);
        const float queue_m = by_time ? static_cast<float>(queue_s(d, slot)) * std::max(free_speed_[slot], 0.1f) : 0.0f;
        for (WaypointGraph::Node n = 0; n < graph_.node_count(); ++n) {
            if (!std::isfinite(to_go[n])) continue;
            const PathPoint node{graph_.end_a(n), graph_.end_b(n)};
            const vec2 aim = aim_point(node.a, node.b, p, radius_[slot], std::nullopt);
            if (!in_clear_sight(p, node, aim, radius_[slot])) continue;
            const float total = std::sqrt(length_sq(aim - p)) + std::sqrt(length_sq(graph_.position(n) - aim)) + to_go[n] + queue_m;
            if (total < best_total) {
                best_total = total;
                best_start = n;
                best_destination = d;
            }
        }
    }
    if (!best_start) {
        const WaypointGraph::Node nearest = *graph_.nearest(p);
        for (WaypointGraph::Node d : candidates) {
            const float c = cost_to_go(d)[nearest];
            if (std::isfinite(c) && c < best_total) {
                best_total = c;
                best_start = nearest;
                best_destination = d;
            }
        }
        if (!best_start)
            throw CrowdError(who + "no destination in sight, and none can be reached from its nearest waypoint " + std::to_string(nearest));
    }
    path_[slot].clear();
    bound_[slot] = best_destination;
    for (WaypointGraph::Node n : graph_.find_path(*best_start, *best_destination)) path_[slot].push_back({graph_.end_a(n), graph_.end_b(n)});
    if (goal_[slot]) path_[slot].push_back({*goal_[slot], *goal_[slot]});
    path_cursor_[slot] = 0;
    arrived_[slot] = 0;
}

float CrowdSystem::smoke_extinction_at(vec2 p) const {
    float k = 0.0f;
    for (const FireSource& f : fires_) {
        if (f.smoke_radius <= 0.0f) continue;
        const float d = std::sqrt(length_sq(p - f.position));
        if (d < f.smoke_radius) k += f.smoke_extinction * (1.0f - d / f.smoke_radius);
    }
    return k;
}

float CrowdSystem::smoke_speed_factor(float extinction) { return std::max(0.1f, 1.0f - 0.057f * extinction / 0.706f); }

double CrowdSystem::next_lapse(std::size_t slot) {
    const auto t = static_cast<double>(params_.emotion.immunity);
    if (params_.emotion.timer == AppraisalTimer::fixed) return t;
    // Exponential of mean t by inversion; 1 - u is in (0, 1], so the log is finite.
    return -t * deterministic_log(1.0 - rng_[slot].uniform_double());
}

void CrowdSystem::build_grid() {
    // Inactive agents are left out (NaN points are not gridded). Cells of 3/4 of the
    // neighbour distance: fewer candidates per query than whole-distance cells, few enough cells.
    grid_points_.resize(size());
    for (std::size_t i = 0; i < size(); ++i) grid_points_[i] = active_[i] ? position_[i] : vec2{std::numeric_limits<float>::quiet_NaN()};
    grid_.build(grid_points_, 0.75f * params_.avoidance.neighbour_distance);
}

bool CrowdSystem::sees(std::size_t observer, vec2 target, float range) const {
    const EmotionParams& e = params_.emotion;
    const vec2 d = target - position_[observer];
    const float d2 = length_sq(d);
    if (d2 > range * range) return false;
    if (e.view_angle_deg < 360.0f && d2 > 0.0f) {
        const float cos_half = std::cos(0.5f * e.view_angle_deg * pi / 180.0f);
        const float along = heading_[observer].x * d.x + heading_[observer].y * d.y;
        // along / |d| >= cos_half without a square root (sign-aware).
        const bool inside = cos_half >= 0.0f ? along >= 0.0f && along * along >= cos_half * cos_half * d2
                                             : along >= 0.0f || along * along <= cos_half * cos_half * d2;
        if (!inside) return false;
    }
    return walls_.empty() || visible(position_[observer], target, 0.0f);  // nobody sees through a wall
}

std::optional<std::uint32_t> CrowdSystem::pick_witness(std::size_t observer) {
    if (params_.emotion.well_mixed) {
        const auto n = static_cast<std::uint32_t>(size());
        if (n < 2) return std::nullopt;
        // Uniform among the others (inactive agents are drawn too and skipped as "nothing seen",
        // keeping the draw O(1); a well-mixed crowd is a model test, nobody leaves it).
        std::uint32_t j = rng_[observer].bounded(n - 1);
        if (j >= observer) ++j;
        if (!active_[j]) return std::nullopt;
        return j;
    }
    const float r = params_.emotion.view_radius + grid_margin_;  // the grid is the step's start
    std::uint32_t count = 0;
    grid_.for_each_within(position_[observer], r, [&](std::uint32_t j) {
        if (j != observer && sees(observer, position_[j], params_.emotion.view_radius)) ++count;
    });
    if (count == 0) return std::nullopt;
    std::uint32_t pick = rng_[observer].bounded(count);
    std::optional<std::uint32_t> chosen;
    grid_.for_each_within(position_[observer], r, [&](std::uint32_t j) {
        if (chosen || j == observer || !sees(observer, position_[j], params_.emotion.view_radius)) return;
        if (pick == 0) chosen = j;
        else --pick;
    });
    return chosen;
}

bool CrowdSystem::in_clear_sight(vec2 from, const PathPoint& w, vec2 aim, float radius) const {
    if (floor_of(aim) != floor_of(from)) return false;  // another floor: by its stair, not in sight
    // A point: the straight walk there keeps a body's width from every wall.
    if (w.a == w.b) return visible(from, aim, radius);
    // A portal: the line to its opening crosses no wall -- the opening keeps the body clear
    // of its own jambs, and someone standing against the wall beside a door must still see
    // the door -- and passes no other wall's end nearer than a body's width: a body heading
    // for the next door past another door's jamb (out of a room into a corridor as narrow as
    // the door) would catch on it and be pushed back into the room (found by the V&V suite,
    // NIST TN 1822 Verif.3.1).
    const float r2 = radius * radius;
    const auto own_jamb = [&](vec2 p) { return length_sq(p - w.a) < 1e-8f || length_sq(p - w.b) < 1e-8f; };
    return !any_wall_near_segment(from, aim, radius, [&](const Wall& wall) {
        if (segment::cross_each_other(from, aim, wall.a, wall.b)) return true;
        for (const vec2 end : {wall.a, wall.b})
            if (!own_jamb(end) && segment::distance_sq(end, from, aim) < r2) return true;
        return false;
    });
}

bool CrowdSystem::visible(vec2 from, vec2 to, float clearance) const {
    if (floor_of(from) != floor_of(to)) return false;  // nobody sees through a floor
    return !any_wall_near_segment(from, to, clearance, [&](const Wall& w) { return !segment::clear_of(from, to, w.a, w.b, clearance); });
}

void CrowdSystem::update_group_centres() {
    // Serial, in slot order: the same sums whatever the thread count.
    group_centre_.assign(group_numbers_.size(), vec2{0.0f});
    group_count_.assign(group_numbers_.size(), 0);
    for (std::size_t i = 0; i < size(); ++i) {
        const std::int32_t g = group_index_[i];
        if (g < 0 || !active_[i] || arrived_[i] || kind_[i] != AgentKind::walker) continue;
        group_centre_[static_cast<std::size_t>(g)] += position_[i];
        ++group_count_[static_cast<std::size_t>(g)];
    }
    for (std::size_t g = 0; g < group_centre_.size(); ++g)
        if (group_count_[g] > 0) group_centre_[g] /= static_cast<float>(group_count_[g]);
}

void CrowdSystem::navigate(std::size_t begin, std::size_t end) {
    const PanicParams& panic = params_.panic;
    for (std::size_t i = begin; i < end; ++i) {
        preferred_[i] = vec2{0.0f};
        if (!active_[i]) velocity_[i] = vec2{0.0f};  // out of the simulation: stands (and is not in the grid)
        if (!active_[i] || arrived_[i] || kind_[i] != AgentKind::walker || path_[i].empty()) continue;
        if (time_ < start_at_[i]) continue;  // not yet set off (its pre-movement time)
        const auto& path = path_[i];
        std::uint32_t& cursor = path_cursor_[i];
        const std::uint32_t last = static_cast<std::uint32_t>(path.size() - 1);
        const vec2 p = position_[i];
        const float reach2 = params_.waypoint_reach * params_.waypoint_reach;
        // Through a stair's head onto its other floor: the waypoint left on the floor it came
        // from is done (a stair's head is a pair of waypoints, one on each floor).
        while (cursor < last && floor_of(path[cursor].a) != floor_of(p) && floor_of(path[cursor + 1].a) == floor_of(p)) ++cursor;
        const auto middle = [&](std::uint32_t k) { return 0.5f * (path[k].a + path[k].b); };
        const auto aim = [&](std::uint32_t k) {
            // The next waypoint as seen from this one's floor (the same place, at a stair's head).
            return aim_point(path[k].a, path[k].b, p, radius_[i],
                             k < last ? std::optional<vec2>(onto_floor_of(middle(k + 1), path[k].a)) : std::nullopt);
        };
        // A point is passed within waypoint_reach; a portal once the agent is through it; a
        // stair's head by going on to the other floor.
        const auto passed = [&](std::uint32_t k, vec2 target) {
            if (path[k].a == path[k].b) return length_sq(target - p) < reach2;
            return floor_of(path[k + 1].a) == floor_of(path[k].a) && through_portal(path[k].a, path[k].b, p, middle(k + 1));
        };
        vec2 target = aim(cursor);
        while (cursor < last && passed(cursor, target)) target = aim(++cursor);
        // Path smoothing: head for the furthest next waypoint in clear sight (a body's width
        // from every wall), so nobody walks back to the node nearest its start or hugs a corner.
        while (cursor < last) {
            const vec2 next = aim(cursor + 1);
            if (!in_clear_sight(p, path[cursor + 1], next, radius_[i])) break;
            target = next;
            ++cursor;
        }
        // Pushed back through a door it had passed (the press at a narrow one does that):
        // head for the door again rather than into the wall between (found by the V&V
        // suite, NIST TN 1822 Verif.3.1).
        while (cursor > 0 && floor_of(path[cursor - 1].a) == floor_of(p) && !visible(p, target, 0.0f)) target = aim(--cursor);
        const vec2 to_target = target - p;
        const float distance = std::sqrt(length_sq(to_target));
        // A goal point is reached within arrive_distance; a destination node (an exit, a
        // meeting point many head for) within destination_radius, or they would queue for
        // the one point.
        const float arrive = goal_[i] ? params_.arrive_distance : params_.destination_radius;
        if (cursor == last && distance < arrive) {
            arrived_[i] = 1;
            if (leaves_[i]) active_[i] = 0;
            continue;
        }
        if (distance <= 0.0f) continue;
        vec2 direction = to_target / distance;
        const float f = fear_[i];
        // Herding: a frightened agent follows where its neighbours go.
        if (panic.herding > 0.0f && f > 0.0f) {
            vec2 mean{0.0f};
            grid_.for_each_within(position_[i], params_.avoidance.neighbour_distance, [&](std::uint32_t j) {
                const float s2 = length_sq(velocity_[j]);
                if (j != i && s2 > 1e-4f) mean += velocity_[j] / std::sqrt(s2);
            });
            if (length_sq(mean) > 1e-6f) {
                const float w = panic.herding * f;
                const vec2 mixed = (1.0f - w) * direction + w * glm::normalize(mean);
                if (length_sq(mixed) > 1e-6f) direction = glm::normalize(mixed);
            }
        }
        float speed = free_speed_[i] * expressive_[i].speed_scale * (1.0f + panic.speed_gain * f);
        // Keep with the group: turn towards its centre when straying, wait or catch up.
        if (const std::int32_t g = group_index_[i]; g >= 0 && group_count_[static_cast<std::size_t>(g)] > 1) {
            const GroupParams& gp = params_.groups;
            const vec2 to_centre = group_centre_[static_cast<std::size_t>(g)] - position_[i];
            const float d = std::sqrt(length_sq(to_centre));
            if (d > gp.radius) {
                const float ahead = -(to_centre.x * direction.x + to_centre.y * direction.y);  // > 0: the centre is behind
                if (ahead > gp.radius) speed *= gp.wait_speed;
                else if (ahead < -gp.radius) speed *= gp.catch_up_speed;
                const float w = gp.cohesion * std::min(1.0f, (d - gp.radius) / gp.radius);
                const vec2 mixed = (1.0f - w) * direction + w * (to_centre / d);
                if (length_sq(mixed) > 1e-6f) direction = glm::normalize(mixed);
            }
        }
        if (outside_smoke_on_) speed *= smoke_speed_factor(outside_smoke_[i]);
        else if (!fires_.empty()) speed *= smoke_speed_factor(smoke_extinction_at(position_[i]));
        if (!stairs_.empty()) speed = stair_speed(i, direction, speed);
        if (cursor == last) speed = std::min(speed, distance);  // slow down into the goal
        // A slight sideways jitter breaks the symmetric standoffs that freeze ORCA agents
        // in a jam (two agents pressing on each other's line); people shuffle too.
        const float jitter = params_.avoidance.jitter * static_cast<float>(rng_[i].uniform(-1.0, 1.0));
        direction = glm::normalize(direction + jitter * vec2{-direction.y, direction.x});
        preferred_[i] = direction * speed;
    }
}

void CrowdSystem::avoid_and_move(std::size_t begin, std::size_t end, float dt) {
    // [begin, end) are ranks in the grid's cell order: neighbouring agents are processed
    // together, and their data is read from the rank-ordered copies (contiguous).
    const AvoidanceParams& a = params_.avoidance;
    const PanicParams& panic = params_.panic;
    const std::span<const std::uint32_t> order = grid_.order();
    std::array<std::uint32_t, max_neighbours_kept> nearest{};
    orca::Others others;
    static_assert(orca::Others::capacity >= max_neighbours_kept);
    const std::size_t keep = neighbours_kept();
    NearestNeighbours selector(keep);
    const std::span<const vec2> points = grid_.points_by_rank();
    for (std::size_t rank = begin; rank < end; ++rank) {
        const std::uint32_t i = order[rank];
        const vec2 p = position_[i];
        const float f = fear_[i];
        const float radius = ranked_radius_[rank];
        const float horizon = a.time_horizon * (1.0f - panic.horizon_scale * f);
        const float wall_horizon = a.wall_time_horizon * (1.0f - panic.horizon_scale * f);
        // Walkers may go up to 1.3x their preferred speed to get out of the way (peak
        // walking speeds in the pedestrian literature); standing agents may yield at half speed.
        const float preferred_speed = std::sqrt(length_sq(preferred_[i]));
        const float max_speed = kind_[i] == AgentKind::walker && !arrived_[i]
                                    ? std::max(preferred_speed, 1.3f * free_speed_[i] * (1.0f + panic.speed_gain * f))
                                    : 0.5f * free_speed_[i];
        orca::Problem problem;
        const float wall_range = radius + wall_horizon * max_speed + 0.1f;
        for_walls_near(p, wall_range, [&](const Wall& w) {
            const vec2 q = segment::closest_point(p, w.a, w.b);
            if (length_sq(q - p) < wall_range * wall_range) problem.add_wall(p, radius, q, wall_horizon, dt);
        });
        // The `keep` nearest neighbours, by distance then rank (a deterministic set).
        // (Inactive agents are not in the grid.)
        std::size_t count = 0;
        if (keep > 0) {
            const float r2 = a.neighbour_distance * a.neighbour_distance;
            const auto self = static_cast<std::uint32_t>(rank);
            grid_.for_each_run_near(p, a.neighbour_distance,
                                    [&](std::uint32_t first, std::uint32_t last) { selector.offer_run(points, first, last, p, r2, self); });
            count = selector.finish(nearest.data());
        }
        contact_count_[rank] = static_cast<std::uint8_t>(count);
        std::copy_n(nearest.begin(), count, contact_rank_.begin() + static_cast<std::ptrdiff_t>(rank * keep));
        others.clear();
        for (std::size_t n = 0; n < count; ++n) {
            const std::uint32_t k = nearest[n];
            others.add(points[k], ranked_velocity_[k], ranked_radius_[k]);
        }
        problem.add_neighbours(p, velocity_[i], radius, others, horizon, dt);
        // Headway (Seyfried et al. 2005's speed-spacing rule): a walker goes no faster than
        // (d - a) / T, d the distance to the nearest person ahead in its lane walking its way
        // (someone standing, crossing or merging at an angle is ORCA's business) -- what
        // makes speed fall with density as Weidmann's data do; ORCA alone lets a dense crowd
        // walking one way keep its free speed.
        vec2 preferred = preferred_[i];
        const bool headway = a.headway_time > 0.0f && preferred_speed > 0.0f;
        const float front =
            headway ? headway_distance(others, p, radius, preferred, preferred_speed, 1.0f / preferred_speed, a.headway_lane, a.headway_cone)
                    : std::numeric_limits<float>::infinity();
        if (headway && std::isfinite(front)) {
            const float cap = std::max(0.0f, (front - a.headway_length) / (a.headway_time * (1.0f - panic.horizon_scale * f)));
            if (cap < preferred_speed) preferred *= cap / preferred_speed;
        }
        vec2 v = problem.solve(preferred, max_speed);
        if (!finite(v)) v = vec2{0.0f};
        move(i, v, dt);
    }
}

void CrowdSystem::update_personal_radius(std::size_t i, float dt) {
    // From the velocity at the step's start (the same for every agent that reads it). The
    // radius shrinks at once but grows over radius_growth_time from standing to walking: ORCA
    // may change a velocity in one step, and a bubble that grew as fast would overlap the
    // neighbours it was packed against.
    const AvoidanceParams& a = params_.avoidance;
    const float standing = a.standing_radius;
    const float v0 = free_speed_[i];
    const float walking = v0 > 0.0f ? std::min(1.0f, std::sqrt(length_sq(velocity_[i])) / v0) : 0.0f;
    // Panic shrinks the margin people keep, too.
    const float target = radius_[i] * (standing + (1.0f - standing) * walking) * (1.0f - params_.panic.radius_scale * fear_[i]);
    const float growth = radius_[i] * (1.0f - standing) * dt / a.radius_growth_time;
    personal_radius_[i] = std::min(target, personal_radius_[i] + growth);
}

vec2 CrowdSystem::out_of_walls(vec2 p, float radius) const {
    // Wall after wall in index order, each push from where the last one left the body.
    const auto push_out = [radius](vec2& at, const Wall& w) {
        const vec2 q = segment::closest_point(at, w.a, w.b);
        const vec2 away = at - q;
        const float d2 = length_sq(away);
        if (d2 < radius * radius && d2 > 0.0f) at = q + away * (radius / std::sqrt(d2));
    };
    // Through the index: the walls within 3 r, as long as the pushes keep the body within
    // 2 r of where it started -- then every wall left out stays further than r and a scan of
    // them all would have pushed the same (bit for bit). Pushed further: scan them all.
    if (walls_.empty()) return p;
    WallGrid::Candidates near;
    if (walls_indexed_ && params_.wall_grid)
        if (const auto n = wall_grid_.near_point(p, 3.0f * radius, near)) {
            vec2 at = p;
            bool stayed_near = true;
            for (std::size_t k = 0; k < *n && stayed_near; ++k) {
                push_out(at, walls_[near[k]]);
                stayed_near = length_sq(at - p) <= 4.0f * radius * radius;
            }
            if (stayed_near) return at;
        }
    for (const Wall& w : walls_) push_out(p, w);
    return p;
}

bool CrowdSystem::separate(std::size_t begin, std::size_t end, std::span<const vec2> from, std::span<vec2> to) const {
    // Bodies do not interpenetrate: where ORCA's half-planes left nothing feasible (a press
    // at a door, a jam where streams cross) and it took the least-bad velocity, each agent
    // steps out of half of every overlap with the neighbours avoidance considered -- Jacobi
    // passes (`from` -> `to`), so the result does not depend on the order.
    const std::span<const std::uint32_t> order = grid_.order();
    const std::size_t stride = neighbours_kept();
    bool pushed = false;
    for (std::size_t rank = begin; rank < end; ++rank) {
        const std::uint32_t i = order[rank];
        const vec2 p = from[i];
        vec2 push{0.0f};
        for (std::size_t n = 0; n < contact_count_[rank]; ++n) {
            const std::uint32_t j = order[contact_rank_[rank * stride + n]];
            const vec2 d = p - from[j];
            const float reach = personal_radius_[i] + personal_radius_[j];
            const float d2 = length_sq(d);
            if (d2 >= reach * reach || d2 <= 0.0f) continue;
            const float dist = std::sqrt(d2);
            push += d * (0.5f * (reach - dist) / dist);
        }
        if (push == vec2{0.0f}) {
            to[i] = p;
            continue;
        }
        to[i] = out_of_walls(p + push, personal_radius_[i]);
        pushed = true;
    }
    return pushed;
}

void CrowdSystem::move(std::size_t i, vec2 v, float dt) {
    if (!active_[i]) {
        velocity_[i] = vec2{0.0f};
        return;
    }
    velocity_[i] = v;
    // Walls are hard: whatever avoidance chose, nobody ends a step inside one.
    position_[i] = out_of_walls(position_[i] + v * dt, personal_radius_[i]);
    const float s2 = length_sq(v);
    if (s2 > 0.01f) {
        const float turn = blend_factor(dt, 0.2f);
        const vec2 h = heading_[i] + (v / std::sqrt(s2) - heading_[i]) * turn;
        if (length_sq(h) > 1e-8f) heading_[i] = glm::normalize(h);
    }
}

void CrowdSystem::perceive(std::size_t begin, std::size_t end, double t_end) {
    const EmotionParams& e = params_.emotion;
    for (std::size_t i = begin; i < end; ++i) {
        witness_count_[i] = 0;
        fear_drive_[i] = 0.0f;
        if (!active_[i] || kind_[i] == AgentKind::calming) continue;
        // The appraisal events due in this step, each with the agent it perceives.
        std::uint8_t n = 0;
        while (n < max_events_per_step && next_appraisal_[i] <= t_end) {
            const auto w = pick_witness(i);
            witness_[i][n++] = w ? *w : no_slot;
            next_appraisal_[i] += next_lapse(i);
        }
        witness_count_[i] = n;
        // Fear sources in view: fire (seen from further than emotions are read) and calming agents.
        float drive = 0.0f;
        for (const FireSource& f : fires_) {
            if (f.intensity <= 0.0f || !sees(i, f.position, e.fire_view_distance)) continue;
            const float dist = std::sqrt(length_sq(f.position - position_[i]));
            drive += e.fire_fear_rate * f.intensity * std::max(0.0f, 1.0f - dist / e.fire_view_distance);
        }
        for (std::uint32_t c : calming_slots_)
            if (sees(i, position_[c], e.view_radius)) {
                drive -= e.calm_rate;
                break;
            }
        fear_drive_[i] = drive;
    }
}

void CrowdSystem::appraise(std::size_t begin, std::size_t end, float dt) {
    const EmotionParams& e = params_.emotion;
    const float history_keep = 1.0f - blend_factor(dt, e.history_time);
    const float express = blend_factor(dt, params_.expressive_time);
    for (std::size_t i = begin; i < end; ++i) {
        appraisal_count_[i] = 0;
        contagion_count_[i] = 0;
        if (!active_[i]) continue;
        for (std::uint8_t k = 0; k < witness_count_[i]; ++k) {
            const float draw = rng_[i].uniform_float();  // drawn for every event: streams stay aligned
            ++appraisal_count_[i];
            const std::uint32_t w = witness_[i][k];
            if (w == no_slot) continue;
            const float s = std::clamp(susceptibility_[i] + e.history_gain * history_[i] + e.fear_gain * fear_[i], 0.0f, 1.0f);
            if (!(draw < s)) continue;
            bool affected = false;
            const float other = emotion_before_[w];
            if (mood_of(other) != 0 || e.neutral_contagious || e.strategy == ContagionStrategy::continuous) {
                const float next = contagion_result(e.strategy, emotion_[i], other, e.continuous_rate);
                affected = next != emotion_[i];
                emotion_[i] = next;
            }
            if (fear_before_[w] > fear_[i]) {
                fear_[i] += e.fear_transfer * (fear_before_[w] - fear_[i]);
                affected = true;
            }
            if (affected) {
                ++contagion_count_[i];
                history_[i] += 1.0f;
            }
        }
        history_[i] *= history_keep;
        float f = fear_[i];
        if (fear_drive_[i] != 0.0f) f += fear_drive_[i] * dt;
        else f -= e.fear_decay * dt;
        fear_[i] = kind_[i] == AgentKind::calming ? 0.0f : std::clamp(f, 0.0f, 1.0f);
        const ExpressiveMotion target = expressive_target(emotion_[i], fear_[i]);
        ExpressiveMotion& m = expressive_[i];
        m.speed_scale += (target.speed_scale - m.speed_scale) * express;
        m.stride += (target.stride - m.stride) * express;
        m.head_pitch += (target.head_pitch - m.head_pitch) * express;
        m.torso_pitch += (target.torso_pitch - m.torso_pitch) * express;
        m.arm_swing += (target.arm_swing - m.arm_swing) * express;
    }
}

void CrowdSystem::step(float dt, JobSystem* jobs) {
    if (!(dt > 0.0f) || !std::isfinite(dt)) throw CrowdError("crowd step: dt must be a positive number of seconds");
    const std::size_t n = size();
    const double t_end = time_ + static_cast<double>(dt);
    index_walls();
    separated_.resize(n);
    witness_.resize(n);
    witness_count_.resize(n);
    fear_drive_.resize(n);
    appraisal_count_.resize(n);
    contagion_count_.resize(n);

    if (params_.exit_choice.smoke_closes > 0.0f && !fires_.empty()) close_exits_in_smoke();
    // By travel time: every so often, who is not yet through a door looks at the ways out again.
    if (params_.exit_choice.rule == ExitChoiceParams::Rule::travel_time && time_ + 1e-9 >= next_exit_review_) {
        next_exit_review_ = time_ + std::max(params_.exit_choice.reevaluate_s, 0.1);
        for (std::size_t i = 0; i < n; ++i)
            if (kind_[i] == AgentKind::walker && active_[i] && !arrived_[i] && !goal_[i] && !destination_[i] && !path_[i].empty() &&
                path_cursor_[i] + 1 < path_[i].size())
                plan(i);
    }

    // Navigation: where everyone is (the grid), then paths and preferred velocities.
    auto t0 = std::chrono::steady_clock::now();
    build_grid();
    calming_slots_.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (kind_[i] == AgentKind::calming && active_[i]) calming_slots_.push_back(static_cast<std::uint32_t>(i));
    update_group_centres();
    for_range(jobs, n, light_grain, [&](std::size_t b, std::size_t e) { navigate(b, e); });
    stage_ms_.navigation += ms_since(t0);

    // Avoidance, then every agent moves.
    t0 = std::chrono::steady_clock::now();
    if (params_.avoidance.enabled) {
        // Active agents only, in the grid's cell order (inactive ones stand: navigate).
        const std::span<const std::uint32_t> order = grid_.order();
        ranked_velocity_.resize(order.size());
        ranked_radius_.resize(order.size());
        contact_count_.resize(order.size());
        contact_rank_.resize(order.size() * neighbours_kept());
        for_range(jobs, order.size(), light_grain, [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) {
                const std::uint32_t i = order[k];
                update_personal_radius(i, dt);
                ranked_velocity_[k] = velocity_[i];
                ranked_radius_[k] = personal_radius_[i];
            }
        });
        // Each agent moves as soon as its velocity is chosen: avoidance reads the others
        // only through the grid's points and the ranked copies, never position_ or velocity_.
        for_range(jobs, order.size(), avoidance_grain, [&](std::size_t b, std::size_t e) { avoid_and_move(b, e, dt); });
        // Contacts: a second pass only when the first moved anyone (ping-pong buffers).
        std::atomic<bool> pushed{false};
        for_range(jobs, order.size(), light_grain, [&](std::size_t b, std::size_t e) {
            if (separate(b, e, position_, separated_)) pushed.store(true, std::memory_order_relaxed);
        });
        if (pushed.load()) for_range(jobs, order.size(), light_grain, [&](std::size_t b, std::size_t e) { separate(b, e, separated_, position_); });
    } else {
        for_range(jobs, n, light_grain, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                if (active_[i]) update_personal_radius(i, dt);
                move(i, preferred_[i], dt);
            }
        });
    }
    // Through a stair's head: onto the other floor.
    if (!stairs_.empty())
        for_range(jobs, n, light_grain, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i)
                if (active_[i]) change_floor(i);
        });
    stage_ms_.avoidance += ms_since(t0);

    // Perception at the new positions, through the step's grid: nobody moved further than
    // max_move, so querying view_radius + max_move finds everyone now within view_radius
    // (sees() checks the exact current distance) -- no second grid build per step.
    t0 = std::chrono::steady_clock::now();
    float fastest = 0.0f;
    for (std::size_t i = 0; i < n; ++i) fastest = std::max(fastest, length_sq(velocity_[i]));
    grid_margin_ = 2.0f * std::sqrt(fastest) * dt + 1e-4f;
    for_range(jobs, n, light_grain, [&](std::size_t b, std::size_t e) { perceive(b, e, t_end); });
    stage_ms_.perception += ms_since(t0);

    // Contagion: every agent appraises what it perceived against the step's starting moods.
    t0 = std::chrono::steady_clock::now();
    emotion_before_.assign(emotion_.begin(), emotion_.end());
    fear_before_.assign(fear_.begin(), fear_.end());
    for_range(jobs, n, light_grain, [&](std::size_t b, std::size_t e) { appraise(b, e, dt); });
    for (std::size_t i = 0; i < n; ++i) {
        appraisals_ += appraisal_count_[i];
        contagions_ += contagion_count_[i];
    }
    stage_ms_.contagion += ms_since(t0);
    time_ = t_end;
}

std::uint64_t CrowdSystem::state_hash() const {
    StateHasher h;
    h.value(time_);
    h.span(std::span<const std::uint32_t>(id_));
    h.span(std::span<const vec2>(position_));
    h.span(std::span<const vec2>(velocity_));
    h.span(std::span<const vec2>(heading_));
    h.span(std::span<const float>(emotion_));
    h.span(std::span<const float>(fear_));
    h.span(std::span<const float>(personal_radius_));
    h.span(std::span<const float>(history_));
    if (outside_smoke_on_) h.span(std::span<const float>(outside_smoke_));
    h.span(std::span<const double>(next_appraisal_));
    h.span(std::span<const std::uint8_t>(active_));
    h.span(std::span<const std::uint8_t>(arrived_));
    h.span(std::span<const std::uint32_t>(path_cursor_));
    if (any_start_at_) h.span(std::span<const double>(start_at_));
    for (const Pcg32& r : rng_) h.value(r.state());
    return h.digest();
}

}  // namespace cave
