#include "cave/training/building.hpp"

#include <algorithm>
#include <cmath>

namespace cave::training {

namespace {

constexpr float door_thickness = 0.05f;
constexpr float body_low = 0.3f, body_high = 1.8f;  // what of a body collides, above its feet

// Pieces of a wall between its openings, and the lintels above them.
void add_wall(const WallSegment& w, std::vector<Box3>& out) {
    const bool along_x = w.from.y == w.to.y;
    const float start = along_x ? w.from.x : w.from.y;
    const float sign = (along_x ? w.to.x - w.from.x : w.to.y - w.from.y) > 0 ? 1.0f : -1.0f;
    const float length = glm::length(w.to - w.from);
    const float across = along_x ? w.from.y : w.from.x;
    auto box = [&](float a, float b, float y0, float y1) {
        if (b - a < 1e-4f || y1 - y0 < 1e-4f) return;
        const float p = start + sign * a, q = start + sign * b;
        Box3 r;
        r.color = w.color;
        r.name = "wall";
        const float lo = std::min(p, q), hi = std::max(p, q);
        if (along_x) {
            r.min = vec3(lo, y0, across - w.thickness / 2);
            r.max = vec3(hi, y1, across + w.thickness / 2);
        } else {
            r.min = vec3(across - w.thickness / 2, y0, lo);
            r.max = vec3(across + w.thickness / 2, y1, hi);
        }
        out.push_back(r);
    };
    std::vector<Opening> openings = w.openings;
    std::sort(openings.begin(), openings.end(), [](const Opening& a, const Opening& b) { return a.at < b.at; });
    float cursor = 0;
    for (const Opening& o : openings) {
        box(cursor, o.at - o.width / 2, w.base, w.base + w.height);
        box(o.at - o.width / 2, o.at + o.width / 2, w.base + o.height, w.base + w.height);
        cursor = o.at + o.width / 2;
    }
    box(cursor, length, w.base, w.base + w.height);
}

bool circle_hits(vec2 p, float radius, const Box3& b) {
    const float cx = std::clamp(p.x, b.min.x, b.max.x), cz = std::clamp(p.y, b.min.z, b.max.z);
    const float dx = p.x - cx, dz = p.y - cz;
    return dx * dx + dz * dz < radius * radius;
}

bool overlaps_body(const Box3& b, float y) { return b.max.y > y + body_low && b.min.y < y + body_high; }

}  // namespace

Building::Building(const Scenario& s) : floors_(s.floors) {
    for (const WallSegment& w : s.walls) add_wall(w, boxes_);
    solid_.assign(boxes_.size(), true);
    for (const BoxSpec& b : s.boxes) {
        boxes_.push_back({b.min, b.max, b.color, b.emissive, b.name});
        solid_.push_back(b.solid);
    }
    for (const DoorSpec& d : s.doors) doors_.push_back({d, d.open ? 1.0f : 0.0f, false});
}

std::optional<float> Building::floor_height(vec2 p, float y, float step) const {
    std::optional<float> best;
    for (const FloorArea& f : floors_) {
        if (!f.contains(p)) continue;
        const float h = f.height_at(p);
        if (h <= y + step && (!best || h > *best)) best = h;
    }
    return best;
}

Box3 Building::door_box(const Door& d) const {
    // Closed until it has nearly swung open: a half-open door blocks the doorway anyway.
    vec2 dir = d.spec.closed_direction;
    if (d.open >= 0.9f) {
        const float s = d.spec.open_degrees > 0 ? 1.0f : -1.0f;  // counter-clockwise from above: (x, z) -> (z, -x)
        dir = s > 0 ? vec2(dir.y, -dir.x) : vec2(-dir.y, dir.x);
    }
    const vec2 h(d.spec.hinge.x, d.spec.hinge.z);
    const vec2 end = h + dir * d.spec.width;
    const vec2 normal(-dir.y, dir.x);
    const vec2 a = glm::min(h, end) - glm::abs(normal) * (door_thickness / 2);
    const vec2 b = glm::max(h, end) + glm::abs(normal) * (door_thickness / 2);
    Box3 box;
    box.min = vec3(a.x, d.spec.hinge.y, a.y);
    box.max = vec3(b.x, d.spec.hinge.y + d.spec.height, b.y);
    box.color = d.spec.color;
    box.name = d.spec.name;
    return box;
}

bool Building::blocked(vec2 p, float y, float radius) const {
    for (std::size_t i = 0; i < boxes_.size(); ++i)
        if (solid_[i] && overlaps_body(boxes_[i], y) && circle_hits(p, radius, boxes_[i])) return true;
    for (const Door& d : doors_) {
        const Box3 b = door_box(d);
        if (overlaps_body(b, y) && circle_hits(p, radius, b)) return true;
    }
    return false;
}

vec2 Building::move(vec2 p, float y, vec2 delta, float radius) const {
    // Axis by axis: blocked in one, the body slides along the other. A body that starts
    // inside something (a door closing on it cannot happen; a bad start can) may leave it.
    const bool stuck = blocked(p, y, radius);
    vec2 q = p;
    const vec2 try_x(q.x + delta.x, q.y);
    if (stuck || !blocked(try_x, y, radius)) q = try_x;
    const vec2 try_z(q.x, q.y + delta.y);
    if (stuck || !blocked(try_z, y, radius)) q = try_z;
    return q;
}

std::optional<std::size_t> Building::door_in_reach(vec2 p, float y, vec2 forward, float reach) const {
    std::optional<std::size_t> best;
    float best_d = reach;
    for (std::size_t i = 0; i < doors_.size(); ++i) {
        const Door& d = doors_[i];
        if (d.open > 0 || d.opening) continue;
        if (std::abs(d.spec.hinge.y - y) > 1.0f) continue;
        const vec2 middle = vec2(d.spec.hinge.x, d.spec.hinge.z) + d.spec.closed_direction * (d.spec.width / 2);
        const vec2 to = middle - p;
        const float dist = glm::length(to);
        if (dist > best_d || (dist > 0.05f && glm::dot(to / dist, forward) < 0.3f)) continue;
        best = i, best_d = dist;
    }
    return best;
}

bool Building::open_door(std::size_t i) {
    Door& d = doors_.at(i);
    if (d.spec.locked || d.opening || d.open > 0) return false;
    d.opening = true;
    return true;
}

void Building::step(float dt) {
    for (Door& d : doors_) {
        if (!d.opening) continue;
        d.open = std::min(1.0f, d.open + dt / door_swing_s);
        if (d.open >= 1.0f) d.opening = false;
    }
}

mat4 Building::door_matrix(std::size_t i) const {
    const Door& d = doors_.at(i);
    const float closed_angle = std::atan2(-d.spec.closed_direction.y, d.spec.closed_direction.x);  // about +y, x towards -z
    const float angle = closed_angle + glm::radians(d.spec.open_degrees) * d.open;
    mat4 m = glm::translate(mat4(1.0f), d.spec.hinge);
    m = glm::rotate(m, angle, vec3(0, 1, 0));
    // The panel along local +x from the hinge, standing on its foot.
    m = glm::translate(m, vec3(d.spec.width / 2, d.spec.height / 2, 0));
    return glm::scale(m, vec3(d.spec.width, d.spec.height, door_thickness));
}

}  // namespace cave::training
