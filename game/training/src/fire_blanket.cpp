#include "cave/training/fire_blanket.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/hash.hpp"
#include "cave/physics/cloth.hpp"

namespace cave::training {

namespace {
constexpr float hand_radius_m = 0.06f;
constexpr float lies_on_rim_below_m = 0.03f, lies_on_rim_above_m = 0.15f;  // cover(): how near the rim's height
constexpr int rim_samples = 16;
}  // namespace

FireBlanket::FireBlanket(FireBlanketSpec spec, std::vector<Collider> colliders) : spec_(spec) {
    cloth_.colliders = std::move(colliders);
    hand_collider_ = cloth_.colliders.size();
    cloth_.colliders.push_back({Collider::Kind::sphere, vec3(0.0f, -100.0f, 0.0f), vec3(0.0f), hand_radius_m, 0.3f});
    // Woven glass fibre: hardly stretches, folds easily; 100 Hz in four substeps, so a
    // quick swing of the arm does not pull it through the pan.
    cloth_.settings.dt = 0.01f;
    cloth_.settings.substeps = 4;
    cloth_.settings.iterations = 10;
    cloth_.settings.damping = 0.8f;
    cloth_.settings.collision_margin = 0.012f;
    cloth_.stretch.compliance = 1e-6f;
    cloth_.bending.compliance = 50.0f;  // limp: it drapes over the pan's rim (0.05 stands like card)
}

void FireBlanket::hold_points(vec3 hand, vec3 aim, vec3& left, vec3& right) {
    const float along = glm::length(aim);
    const vec3 a = along > 1e-6f ? aim / along : vec3(0, 0, -1);
    const vec3 across = glm::cross(a, vec3(0, 1, 0));
    if (glm::length(across) > 0.2f) side_ = glm::normalize(across);
    const vec3 centre = hand + a * spec_.hold_distance_m;
    left = centre - side_ * (0.5f * spec_.size_m);
    right = centre + side_ * (0.5f * spec_.size_m);
}

vec3 FireBlanket::move_tab(vec3 from, vec3 to) const {
    // The hands cannot push a tab into a wall or through the stove: it stops on the surface.
    // In short moves from where it was, so a hand reaching deep into a wall does not push
    // the tab out through the wall's far side.
    constexpr int moves = 8;
    vec3 x = from;
    for (int m = 1; m <= moves; ++m) {
        x += (to - from) * (1.0f / moves);
        for (std::size_t k = 0; k < cloth_.colliders.size(); ++k)
            if (k != hand_collider_) x = push_out(cloth_.colliders[k], x, cloth_.settings.collision_margin);
    }
    return x;
}

void FireBlanket::pin_tabs(vec3 left, vec3 right, bool moving) {
    Particles& p = cloth_.particles;
    const std::uint32_t tabs[2] = {0, spec_.particles - 1};
    const vec3 at[2] = {left, right};
    for (int k = 0; k < 2; ++k) {
        p.position[tabs[k]] = p.previous[tabs[k]] = moving ? move_tab(p.position[tabs[k]], at[k]) : at[k];
        p.velocity[tabs[k]] = vec3(0.0f);
        p.inv_mass[tabs[k]] = 0.0f;
    }
}

void FireBlanket::take(vec3 hand, vec3 aim) {
    vec3 left, right;
    hold_points(hand, aim, left, right);
    if (state_ == State::stowed) {
        // Out of the holder it unfolds hanging from the tabs.
        ClothSpec c;
        c.columns = c.rows = spec_.particles;
        c.origin = left;
        c.u = right - left;
        c.v = vec3(0.0f, -spec_.size_m, 0.0f);
        c.mass = spec_.mass_kg;
        add_cloth(cloth_, c);
        cloth_.finalize();
        triangles_ = cloth_triangles(c, 0);
        tab_inverse_mass_ = cloth_.particles.inv_mass[1];
    }
    state_ = State::held;
    pin_tabs(left, right, false);
}

void FireBlanket::release() {
    if (state_ != State::held) return;
    cloth_.particles.inv_mass[0] = cloth_.particles.inv_mass[spec_.particles - 1] = tab_inverse_mass_;
    state_ = State::laid;
}

bool FireBlanket::in_reach(vec3 hand) const {
    if (state_ == State::stowed) return glm::length(hand - spec_.holder) <= spec_.reach_m;
    if (state_ == State::laid) {
        const Particles& p = cloth_.particles;
        return std::min(glm::length(hand - p.position[0]), glm::length(hand - p.position[spec_.particles - 1])) <= spec_.reach_m;
    }
    return false;
}

void FireBlanket::step(float dt, vec3 hand, vec3 aim) {
    if (state_ == State::stowed) return;
    if (state_ == State::held) {
        vec3 left, right;
        hold_points(hand, aim, left, right);
        pin_tabs(left, right, true);
    }
    cloth_.colliders[hand_collider_].a = hand;
    cloth_.settings.dt = dt;
    cloth_.step(PbdSolver::serial);
}

double FireBlanket::cover(vec3 rim_centre, float radius) const {
    if (state_ == State::stowed) return 0;
    const auto& x = cloth_.particles.position;
    int covered = 0;
    for (int k = 0; k <= rim_samples; ++k) {
        // The centre last; the rim just inside its edge.
        const float angle = 6.2831853f * static_cast<float>(k) / static_cast<float>(rim_samples);
        const vec2 p = k == rim_samples ? vec2(rim_centre.x, rim_centre.z)
                                        : vec2(rim_centre.x, rim_centre.z) + 0.97f * radius * vec2(std::cos(angle), std::sin(angle));
        bool under = false;
        for (std::size_t t = 0; t + 2 < triangles_.size() && !under; t += 3) {
            const vec3 a = x[triangles_[t]], b = x[triangles_[t + 1]], c = x[triangles_[t + 2]];
            // Barycentric coordinates in x-z.
            const vec2 ab(b.x - a.x, b.z - a.z), ac(c.x - a.x, c.z - a.z), ap(p.x - a.x, p.y - a.z);
            const float d = ab.x * ac.y - ab.y * ac.x;
            if (std::abs(d) < 1e-9f) continue;
            const float v = (ap.x * ac.y - ap.y * ac.x) / d, w = (ab.x * ap.y - ab.y * ap.x) / d;
            if (v < 0 || w < 0 || v + w > 1) continue;
            const float y = a.y + v * (b.y - a.y) + w * (c.y - a.y);
            under = y >= rim_centre.y - lies_on_rim_below_m && y <= rim_centre.y + lies_on_rim_above_m;
        }
        covered += under ? 1 : 0;
    }
    return static_cast<double>(covered) / static_cast<double>(rim_samples + 1);
}

std::uint64_t FireBlanket::state_hash() const {
    StateHasher h;
    h.value(static_cast<std::uint8_t>(state_));
    if (state_ != State::stowed) h.value(cloth_.state_hash());
    return h.digest();
}

}  // namespace cave::training
