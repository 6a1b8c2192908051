#include "cave/crowd/orca.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "cave/core/lanes.hpp"

namespace cave::orca {

namespace {

constexpr float epsilon = 1e-5f;

float det(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }
float dot2(vec2 a, vec2 b) { return a.x * b.x + a.y * b.y; }
float length_squared(vec2 a) { return dot2(a, a); }

// Optimises along half-plane `line`'s boundary, restricted by the half-planes before it
// and the speed disc. With `direction_opt`, maximises along `optimum` (a direction).
bool solve_on_line(std::span<const HalfPlane> planes, std::size_t line, float radius, vec2 optimum, bool direction_opt, vec2& result) {
    const HalfPlane& h = planes[line];
    const float d = dot2(h.point, h.direction);
    const float discriminant = d * d + radius * radius - length_squared(h.point);
    if (discriminant < 0.0f) return false;  // the boundary misses the speed disc
    const float root = std::sqrt(discriminant);
    float t_left = -d - root, t_right = -d + root;
    for (std::size_t i = 0; i < line; ++i) {
        const float denominator = det(h.direction, planes[i].direction);
        const float numerator = det(planes[i].direction, h.point - planes[i].point);
        if (std::fabs(denominator) <= epsilon) {  // parallel boundaries
            if (numerator < 0.0f) return false;
            continue;
        }
        const float t = numerator / denominator;
        if (denominator >= 0.0f) t_right = std::min(t_right, t);
        else t_left = std::max(t_left, t);
        if (t_left > t_right) return false;
    }
    if (direction_opt) {
        result = h.point + (dot2(optimum, h.direction) > 0.0f ? t_right : t_left) * h.direction;
    } else {
        const float t = std::clamp(dot2(h.direction, optimum - h.point), t_left, t_right);
        result = h.point + t * h.direction;
    }
    return true;
}

// Incremental 2-D linear program (Seidel-style, fixed order). Returns the number of
// half-planes satisfied before the first infeasible one (planes.size() when feasible).
std::size_t solve_planes(std::span<const HalfPlane> planes, float radius, vec2 optimum, bool direction_opt, vec2& result) {
    if (direction_opt) result = optimum * radius;
    else if (length_squared(optimum) > radius * radius) result = optimum / std::sqrt(length_squared(optimum)) * radius;
    else result = optimum;
    for (std::size_t i = 0; i < planes.size(); ++i) {
        if (det(planes[i].direction, planes[i].point - result) > 0.0f) {  // result violates plane i
            const vec2 previous = result;
            if (!solve_on_line(planes, i, radius, optimum, direction_opt, result)) {
                result = previous;
                return i;
            }
        }
    }
    return planes.size();
}

// Infeasible: minimise the largest violation of the agent half-planes (from `first` on),
// keeping the wall half-planes [0, walls) as hard constraints -- a 3-D LP solved as a
// sequence of 2-D ones on projected half-planes.
void solve_least_violation(std::span<const HalfPlane> planes, std::size_t walls, std::size_t first, float radius, vec2& result) {
    float distance = 0.0f;
    std::array<HalfPlane, max_half_planes> projected;  // only [0, count) is read
    for (std::size_t i = first; i < planes.size(); ++i) {
        if (det(planes[i].direction, planes[i].point - result) <= distance) continue;
        std::size_t count = 0;
        for (std::size_t w = 0; w < walls; ++w) projected[count++] = planes[w];
        for (std::size_t j = walls; j < i; ++j) {
            HalfPlane p;
            const float determinant = det(planes[i].direction, planes[j].direction);
            if (std::fabs(determinant) <= epsilon) {
                if (dot2(planes[i].direction, planes[j].direction) > 0.0f) continue;  // same direction
                p.point = 0.5f * (planes[i].point + planes[j].point);
            } else {
                p.point = planes[i].point + (det(planes[j].direction, planes[i].point - planes[j].point) / determinant) * planes[i].direction;
            }
            const vec2 dir = planes[j].direction - planes[i].direction;
            const float len = std::sqrt(length_squared(dir));
            if (len <= epsilon) continue;
            p.direction = dir / len;
            projected[count++] = p;
        }
        const vec2 previous = result;
        const vec2 outward{-planes[i].direction.y, planes[i].direction.x};
        if (solve_planes(std::span<const HalfPlane>(projected.data(), count), radius, outward, true, result) < count)
            result = previous;  // numerical trouble: keep the last good answer
        distance = det(planes[i].direction, planes[i].point - result);
    }
}

}  // namespace

void Problem::push(const HalfPlane& h) {
    if (count_ < max_half_planes) planes_[count_++] = h;
}

void Problem::add_wall(vec2 position, float radius, vec2 closest_wall_point, float time_horizon, float time_step) {
    // The agent alone avoids the wall: its velocity towards the wall may close at most the
    // clearance within the time horizon (or must open it within a step when already too near).
    if (count_ != walls_) return;  // walls must come first
    const vec2 away = position - closest_wall_point;
    const float distance = std::sqrt(length_squared(away));
    if (distance <= epsilon) return;
    const vec2 n = away / distance;
    const float clearance = distance - radius;
    const float limit = clearance >= 0.0f ? -clearance / time_horizon : -clearance / time_step;  // v.n >= limit
    HalfPlane h;
    h.point = limit * n;
    h.direction = vec2{n.y, -n.x};
    push(h);
    walls_ = count_;
}

void Problem::add_neighbour(vec2 position, vec2 velocity, float radius, vec2 other_position, vec2 other_velocity, float other_radius,
                            float time_horizon, float time_step, float responsibility) {
    const vec2 relative_position = other_position - position;
    const vec2 relative_velocity = velocity - other_velocity;
    const float distance_sq = length_squared(relative_position);
    const float combined_radius = radius + other_radius;
    const float combined_radius_sq = combined_radius * combined_radius;
    HalfPlane h;
    vec2 u;
    if (distance_sq > combined_radius_sq) {
        // No collision yet: the velocity obstacle is a cone truncated at 1/time_horizon.
        const float inv_horizon = 1.0f / time_horizon;
        const vec2 w = relative_velocity - inv_horizon * relative_position;
        const float w_length_sq = length_squared(w);
        const float dot = dot2(w, relative_position);
        if (dot < 0.0f && dot * dot > combined_radius_sq * w_length_sq) {
            // Nearest boundary point is on the truncating circle.
            const float w_length = std::sqrt(w_length_sq);
            const vec2 unit_w = w / w_length;
            h.direction = vec2{unit_w.y, -unit_w.x};
            u = (combined_radius * inv_horizon - w_length) * unit_w;
        } else {
            // Nearest boundary point is on a leg of the cone.
            const float leg = std::sqrt(distance_sq - combined_radius_sq);
            if (det(relative_position, w) > 0.0f) {
                h.direction = vec2{relative_position.x * leg - relative_position.y * combined_radius,
                                   relative_position.x * combined_radius + relative_position.y * leg} /
                              distance_sq;
            } else {
                h.direction = -vec2{relative_position.x * leg + relative_position.y * combined_radius,
                                    -relative_position.x * combined_radius + relative_position.y * leg} /
                              distance_sq;
            }
            u = dot2(relative_velocity, h.direction) * h.direction - relative_velocity;
        }
    } else {
        // Already overlapping: get apart within one time step.
        const float inv_step = 1.0f / time_step;
        const vec2 w = relative_velocity - inv_step * relative_position;
        const float w_length = std::sqrt(length_squared(w));
        if (w_length <= epsilon) return;
        const vec2 unit_w = w / w_length;
        h.direction = vec2{unit_w.y, -unit_w.x};
        u = (combined_radius * inv_step - w_length) * unit_w;
    }
    h.point = velocity + responsibility * u;
    push(h);
}

void Problem::add_neighbours(vec2 position, vec2 velocity, float radius, const Others& others, float time_horizon, float time_step,
                             float responsibility) {
    // add_neighbour's three cases in lanes, with its expressions. The truncating circle and
    // the overlap share theirs: both are w = v_rel - p_rel / tau, unit w and the scale
    // (r/tau - |w|), only with tau = the horizon or the time step, chosen per lane first.
    // The leg's direction picks its numerators before dividing (-(a)/d and -(a/d) are the
    // same float). Lanes past the end repeat the last neighbour and are never pushed; the
    // case a lane does not take may hold NaN or infinity, harmlessly.
    using lanes::Floats;
    using lanes::Ints;
    const std::size_t n = others.size();
    const float inv_horizon = 1.0f / time_horizon;
    const float inv_step = 1.0f / time_step;
    for (std::size_t first = 0; first < n; first += lanes::width) {
        const Floats ox = others.lanes_of<Floats>(others.x(), first), oy = others.lanes_of<Floats>(others.y(), first);
        const Floats ovx = others.lanes_of<Floats>(others.vx(), first), ovy = others.lanes_of<Floats>(others.vy(), first);
        const Floats orad = others.lanes_of<Floats>(others.radius(), first);
        const Floats rpx = ox - position.x, rpy = oy - position.y;
        const Floats rvx = velocity.x - ovx, rvy = velocity.y - ovy;
        const Floats distance_sq = rpx * rpx + rpy * rpy;
        const Floats combined_radius = radius + orad;
        const Floats combined_radius_sq = combined_radius * combined_radius;
        const Ints apart = distance_sq > combined_radius_sq;

        const Floats inv_tau = lanes::select(apart, Floats{} + inv_horizon, Floats{} + inv_step);
        const Floats wx = rvx - inv_tau * rpx, wy = rvy - inv_tau * rpy;
        const Floats w_length_sq = wx * wx + wy * wy;
        const Floats w_length = lanes::sqrt(w_length_sq);
        const Floats uwx = wx / w_length, uwy = wy / w_length;
        const Floats w_scale = combined_radius * inv_tau - w_length;
        const Floats dot = wx * rpx + wy * rpy;
        const Ints on_circle = (dot < 0.0f) & (dot * dot > combined_radius_sq * w_length_sq);

        const Floats leg = lanes::sqrt(distance_sq - combined_radius_sq);
        const Ints left_leg = rpx * wy - rpy * wx > 0.0f;
        const Floats leg_x = lanes::select(left_leg, rpx * leg - rpy * combined_radius, -(rpx * leg + rpy * combined_radius)) / distance_sq;
        const Floats leg_y = lanes::select(left_leg, rpx * combined_radius + rpy * leg, -(-rpx * combined_radius + rpy * leg)) / distance_sq;
        const Floats leg_dot = rvx * leg_x + rvy * leg_y;

        const Ints cone_leg = apart & ~on_circle;
        const Floats dir_x = lanes::select(cone_leg, leg_x, uwy), dir_y = lanes::select(cone_leg, leg_y, -uwx);
        const Floats u_x = lanes::select(cone_leg, leg_dot * leg_x - rvx, w_scale * uwx);
        const Floats u_y = lanes::select(cone_leg, leg_dot * leg_y - rvy, w_scale * uwy);
        const Ints kept = apart | ~(w_length <= epsilon);
        const Floats point_x = velocity.x + responsibility * u_x, point_y = velocity.y + responsibility * u_y;
        // Written in any case, kept by moving the count on (planes_ has a spare slot).
        const std::size_t last = std::min(n - first, static_cast<std::size_t>(lanes::width));
        for (std::size_t l = 0; l < last; ++l) {
            HalfPlane& h = planes_[count_];
            h.point = vec2{point_x[l], point_y[l]};
            h.direction = vec2{dir_x[l], dir_y[l]};
            count_ += static_cast<std::size_t>((kept[l] != 0) & (count_ < max_half_planes));
        }
    }
}

vec2 Problem::solve(vec2 preferred, float max_speed) const {
    const std::span<const HalfPlane> planes(planes_.data(), count_);
    vec2 result{0.0f};
    const std::size_t satisfied = solve_planes(planes, max_speed, preferred, false, result);
    if (satisfied < planes.size()) solve_least_violation(planes, walls_, satisfied, max_speed, result);
    return result;
}

}  // namespace cave::orca
