#include "cave/training/fire_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "cave/core/hash.hpp"

namespace cave::training {

const char* to_string(FireClass c) { return c == FireClass::A ? "A" : c == FireClass::B ? "B" : "F"; }

namespace {
constexpr float below_surface_m = 0.12f;  // a column starts a little under its cell (agent skimming the fuel)
}

FireField::FireField(std::vector<BurnableSurface> surfaces, FireParams params) : surfaces_(std::move(surfaces)), params_(params) {
    build_cells();
    build_neighbours();
    agent_reach_.assign(surfaces_.size(), Aabb{});
    for (std::size_t i = 0; i < centre_.size(); ++i) {
        // apply_agent's test: horizontally within the cell's radius, at most below_surface_m under it.
        const float r = 0.6f * std::sqrt(area_[i]) + 0.05f;
        Aabb& box = agent_reach_[surface_[i]];
        box.add(centre_[i] - vec3(r, below_surface_m, r));
        box.add(centre_[i] + vec3(r, 1e6f, r));
    }
    stats_stale_ = true;
}

void FireField::build_cells() {
    for (std::size_t s = 0; s < surfaces_.size(); ++s) {
        const BurnableSurface& b = surfaces_[s];
        const float lu = glm::length(b.u), lv = glm::length(b.v);
        if (!(b.cell_size > 0.0f) || !(lu > 0.0f) || !(lv > 0.0f))
            throw std::invalid_argument("burnable surface '" + b.name + "': edges and cell_size must be positive");
        const auto nu = static_cast<std::uint32_t>(std::max(1.0f, std::round(lu / b.cell_size)));
        const auto nv = static_cast<std::uint32_t>(std::max(1.0f, std::round(lv / b.cell_size)));
        const float area = glm::length(glm::cross(b.u, b.v)) / static_cast<float>(nu * nv);
        for (std::uint32_t j = 0; j < nv; ++j) {
            for (std::uint32_t i = 0; i < nu; ++i) {
                const float fu = (static_cast<float>(i) + 0.5f) / static_cast<float>(nu);
                const float fv = (static_cast<float>(j) + 0.5f) / static_cast<float>(nv);
                centre_.push_back(b.origin + b.u * fu + b.v * fv);
                area_.push_back(area);
                fuel_.push_back(b.fuel_kg_per_m2 * area);
                class_.push_back(b.fire_class);
                surface_.push_back(static_cast<std::uint32_t>(s));
            }
        }
    }
    const std::size_t n = centre_.size();
    fuel_start_ = fuel_;
    heat_.assign(n, 0.0f);
    agent_.assign(n, 0.0f);
    glow_s_.assign(n, 0.0f);
    blanket_s_.assign(n, 0.0f);
    incoming_.assign(n, 0.0f);
    burning_.assign(n, 0);
    knocked_.assign(n, 0);
    agent_on_surface_.assign(surfaces_.size(), 0.0);

    // A 2D grid over x and z: flame columns are vertical, so a point's candidates are the
    // cells of its bucket and the buckets around it.
    Aabb bounds;
    for (const vec3& c : centre_) bounds.add(c);
    if (bounds.empty()) bounds.add(vec3(0.0f));
    grid_origin_ = bounds.min - vec3(grid_size_);
    const vec3 extent = bounds.max - grid_origin_ + vec3(grid_size_);
    grid_dims_ = glm::ivec2(static_cast<int>(std::ceil(extent.x / grid_size_)), static_cast<int>(std::ceil(extent.z / grid_size_)));
    const auto buckets = static_cast<std::size_t>(grid_dims_.x) * static_cast<std::size_t>(grid_dims_.y);
    std::vector<std::uint32_t> count(buckets + 1, 0);
    auto bucket_of = [&](vec3 p) {
        const int bx = std::clamp(static_cast<int>((p.x - grid_origin_.x) / grid_size_), 0, grid_dims_.x - 1);
        const int bz = std::clamp(static_cast<int>((p.z - grid_origin_.z) / grid_size_), 0, grid_dims_.y - 1);
        return static_cast<std::size_t>(bz) * static_cast<std::size_t>(grid_dims_.x) + static_cast<std::size_t>(bx);
    };
    for (const vec3& c : centre_) ++count[bucket_of(c) + 1];
    for (std::size_t b = 0; b < buckets; ++b) count[b + 1] += count[b];
    bucket_start_ = count;
    bucket_cells_.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) bucket_cells_[count[bucket_of(centre_[i])]++] = i;
}

template <class F>
void FireField::for_cells_near(vec3 point, float radius, F&& f) const {
    const int x0 = std::max(0, static_cast<int>((point.x - radius - grid_origin_.x) / grid_size_));
    const int x1 = std::min(grid_dims_.x - 1, static_cast<int>((point.x + radius - grid_origin_.x) / grid_size_));
    const int z0 = std::max(0, static_cast<int>((point.z - radius - grid_origin_.z) / grid_size_));
    const int z1 = std::min(grid_dims_.y - 1, static_cast<int>((point.z + radius - grid_origin_.z) / grid_size_));
    if (point.x + radius < grid_origin_.x || point.z + radius < grid_origin_.z) return;
    for (int z = z0; z <= z1; ++z) {
        for (int x = x0; x <= x1; ++x) {
            const std::size_t b = static_cast<std::size_t>(z) * static_cast<std::size_t>(grid_dims_.x) + static_cast<std::size_t>(x);
            for (std::uint32_t k = bucket_start_[b]; k < bucket_start_[b + 1]; ++k) f(bucket_cells_[k]);
        }
    }
}

void FireField::build_neighbours() {
    // Cells closer than 1.5 cell sizes touch (within a surface: the 8 around; across
    // surfaces: where a seat meets a back, a carpet a wall). A neighbour higher up gets more.
    const std::size_t n = centre_.size();
    neighbour_start_.assign(n + 1, 0);
    std::vector<std::uint32_t> found;
    for (std::uint32_t i = 0; i < n; ++i) {
        const float reach = 1.5f * std::sqrt(area_[i]) + 0.01f;
        found.clear();
        for_cells_near(centre_[i], reach, [&](std::uint32_t j) {
            if (j != i && glm::length(centre_[j] - centre_[i]) <= reach) found.push_back(j);
        });
        std::sort(found.begin(), found.end());
        for (const std::uint32_t j : found) {
            const vec3 d = centre_[j] - centre_[i];
            const float closeness = std::sqrt(area_[i]) / std::max(glm::length(d), 1e-3f);  // 1 beside, 0.71 diagonal
            const float up = d.y > 0.05f ? params_.upward_spread_factor : (d.y < -0.05f ? 0.5f : 1.0f);
            neighbours_.push_back(j);
            neighbour_weight_.push_back(std::min(1.0f, closeness) * up);
        }
        neighbour_start_[i + 1] = static_cast<std::uint32_t>(neighbours_.size());
    }
}

std::uint32_t FireField::ignite_nearest(vec3 point) {
    if (centre_.empty()) throw std::invalid_argument("ignite: the fire field has no cells");
    std::uint32_t best = 0;
    float best_d = std::numeric_limits<float>::max();
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        const float d = glm::length(centre_[i] - point);
        if (d < best_d) best_d = d, best = i;
    }
    ignite(best);
    return best;
}

void FireField::ignite(std::uint32_t cell) {
    if (cell >= centre_.size()) throw std::out_of_range("ignite: no such cell");
    heat_[cell] = 1.0f;
    if (!burning_[cell] && fuel_[cell] > 0.0f) {
        burning_[cell] = 1;
        ++stats_.ignitions;
    }
    stats_stale_ = true;
}

float FireField::intensity(std::uint32_t cell) const {
    if (!burning_[cell]) return 0.0f;
    const float fuel_left = fuel_start_[cell] > 0.0f ? fuel_[cell] / fuel_start_[cell] : 0.0f;
    return heat_[cell] * std::min(1.0f, 4.0f * fuel_left);
}

float FireField::flame_height(std::uint32_t cell) const {
    return intensity(cell) * (class_[cell] == FireClass::A ? params_.flame_height_a : params_.flame_height_b);  // oil's as a liquid's
}

void FireField::step(float dt) {
    const std::size_t n = centre_.size();
    std::fill(incoming_.begin(), incoming_.end(), 0.0f);
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!burning_[i]) continue;
        const float given = params_.spread_per_s * heat_[i] * dt;
        for (std::uint32_t k = neighbour_start_[i]; k < neighbour_start_[i + 1]; ++k) incoming_[neighbours_[k]] += given * neighbour_weight_[k];
    }
    const float decay = std::exp(-params_.agent_decay_per_s * dt);
    for (std::uint32_t i = 0; i < n; ++i) {
        agent_[i] *= decay;
        if (burning_[i]) {
            heat_[i] = std::min(1.0f, heat_[i] + (1.0f - heat_[i]) * params_.heat_rise_per_s * dt + incoming_[i]);
            fuel_[i] = std::max(0.0f, fuel_[i] - params_.burn_kg_per_m2_s * intensity(i) * area_[i] * dt);
            if (fuel_[i] <= 0.0f) burning_[i] = 0;  // burnt out
            continue;
        }
        heat_[i] = std::clamp(heat_[i] + incoming_[i] - params_.cooling_per_s * heat_[i] * dt, 0.0f, 1.0f);
        if (fuel_[i] <= 0.0f || class_[i] == FireClass::F) continue;  // oil lights by its temperature (oil_pan.hpp)
        if (class_[i] == FireClass::A) {
            if (glow_s_[i] > 0.0f) {
                glow_s_[i] -= dt;
                if (glow_s_[i] <= 0.0f && heat_[i] > params_.rekindle_heat) {
                    burning_[i] = 1;  // the embers flare up again
                    ++stats_.rekindles;
                }
                continue;
            }
        } else if (blanket_s_[i] > 0.0f) {
            blanket_s_[i] -= dt;
            if (blanket_s_[i] <= 0.0f) {
                bool neighbour_burns = false;
                for (std::uint32_t k = neighbour_start_[i]; k < neighbour_start_[i + 1]; ++k)
                    neighbour_burns = neighbour_burns || burning_[neighbours_[k]];
                if (neighbour_burns || heat_[i] > params_.ignition_heat) {
                    burning_[i] = 1;  // the vapour finds the flames again
                    heat_[i] = std::max(heat_[i], params_.ignition_heat);
                    ++stats_.flashbacks;
                }
            }
            continue;
        }
        if (heat_[i] > params_.ignition_heat) {
            burning_[i] = 1;
            if (knocked_[i]) {
                ++(class_[i] == FireClass::A ? stats_.rekindles : stats_.flashbacks);
            } else {
                ++stats_.ignitions;
            }
        }
    }
    stats_stale_ = true;
}

void FireField::knock_down(std::uint32_t cell) {
    stats_stale_ = true;
    burning_[cell] = 0;
    knocked_[cell] = 1;
    agent_[cell] = 0.0f;
    if (class_[cell] == FireClass::A) {
        glow_s_[cell] = params_.rekindle_delay_s;
    } else {
        // Smothered: the liquid stops feeding the flames; it is still warm.
        heat_[cell] = std::min(heat_[cell], params_.ignition_heat * 0.6f);
        blanket_s_[cell] = params_.blanket_s;
    }
}

AgentHit FireField::apply_agent(vec3 point, float kg, float cooling_per_kg_m2) {
    if (!(kg > 0.0f)) return AgentHit::none;
    // The cell whose column holds the point, the nearest one horizontally.
    std::uint32_t best = 0;
    float best_d = std::numeric_limits<float>::max();
    AgentHit kind = AgentHit::none;
    for_cells_near(point, 0.75f * grid_size_, [&](std::uint32_t i) {
        const float r = 0.6f * std::sqrt(area_[i]) + 0.05f;
        const vec2 d(point.x - centre_[i].x, point.z - centre_[i].z);
        const float dh = glm::length(d);
        if (dh > r || dh >= best_d) return;
        const float dy = point.y - centre_[i].y;
        if (dy < -below_surface_m) return;
        AgentHit k = AgentHit::none;
        if (burning_[i]) {
            const float h = flame_height(i);
            const float band = std::max(params_.base_band_min_m, params_.base_band * h);
            if (dy <= band) k = AgentHit::base;
            else if (dy <= h) k = AgentHit::tip;
        } else if (dy <= 0.15f && heat_[i] > params_.out_heat) {
            k = AgentHit::fuel;  // on hot fuel's surface: cools it (cold fuel is just floor)
        }
        if (k == AgentHit::none) return;
        best = i, best_d = dh, kind = k;
    });
    if (kind == AgentHit::none) return kind;
    agent_on_surface_[surface_[best]] += static_cast<double>(kg);
    const float per_m2 = kg / area_[best];
    const float effective = kind == AgentHit::tip ? params_.tip_efficiency * per_m2 : per_m2;
    heat_[best] = std::max(0.0f, heat_[best] - cooling_per_kg_m2 * effective);
    stats_stale_ = true;
    if (burning_[best]) {
        agent_[best] += effective;
        if (agent_[best] >= params_.knockdown_kg_per_m2) knock_down(best);
    } else if (knocked_[best]) {
        // Agent on knocked-down fuel keeps it covered.
        if (class_[best] == FireClass::A) glow_s_[best] = std::max(glow_s_[best], params_.rekindle_delay_s * 0.5f);
        else blanket_s_[best] = std::max(blanket_s_[best], params_.blanket_s);
    }
    return kind;
}

FireField::RayHit FireField::trace(vec3 origin, vec3 direction, float max_distance, float step) const {
    RayHit hit;
    const vec3 dir = glm::normalize(direction);
    for (float s = 0.0f; s <= max_distance; s += step) {
        const vec3 p = origin + dir * s;
        float best_d = std::numeric_limits<float>::max();
        for_cells_near(p, 0.75f * grid_size_, [&](std::uint32_t i) {
            if (!burning_[i]) return;
            const float r = 0.6f * std::sqrt(area_[i]) + 0.05f;
            const float dh = glm::length(vec2(p.x - centre_[i].x, p.z - centre_[i].z));
            const float dy = p.y - centre_[i].y;
            const float h = flame_height(i);
            if (dh > r || dh >= best_d || dy < -below_surface_m || dy > h) return;
            const float band = std::max(params_.base_band_min_m, params_.base_band * h);
            best_d = dh;
            hit.kind = dy <= band ? AgentHit::base : AgentHit::tip;
            hit.point = p;
            hit.cell = i;
        });
        if (hit.kind != AgentHit::none) return hit;
    }
    return hit;
}

void FireField::escalate(float heat) {
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        if (!burning_[i]) continue;
        for (std::uint32_t k = neighbour_start_[i]; k < neighbour_start_[i + 1]; ++k) {
            const std::uint32_t j = neighbours_[k];
            incoming_[j] = std::max(incoming_[j], heat);  // once per neighbour, however many burning cells touch it
        }
    }
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        if (incoming_[i] > 0.0f && !burning_[i]) heat_[i] = std::min(1.0f, heat_[i] + incoming_[i]);
        incoming_[i] = 0.0f;
    }
}

bool FireField::force_rekindle(std::uint32_t seed_index) {
    std::vector<std::uint32_t> candidates;
    for (std::uint32_t i = 0; i < centre_.size(); ++i)
        if (knocked_[i] && !burning_[i] && fuel_[i] > 0.0f) candidates.push_back(i);
    if (candidates.empty()) return false;
    const std::uint32_t cell = candidates[seed_index % candidates.size()];
    burning_[cell] = 1;
    heat_[cell] = std::max(heat_[cell], 0.8f);
    glow_s_[cell] = blanket_s_[cell] = 0.0f;
    ++(class_[cell] == FireClass::A ? stats_.rekindles : stats_.flashbacks);
    stats_stale_ = true;
    return true;
}

const FireStats& FireField::stats() const {
    if (stats_stale_) refresh_stats();
    return stats_;
}

void FireField::refresh_stats() const {
    stats_stale_ = false;
    stats_.cells = static_cast<std::uint32_t>(centre_.size());
    stats_.burning = stats_.glowing = 0;
    stats_.intensity_sum = stats_.burning_area_m2 = stats_.max_heat = 0.0f;
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        stats_.max_heat = std::max(stats_.max_heat, heat_[i]);
        if (burning_[i]) {
            ++stats_.burning;
            stats_.intensity_sum += intensity(i);
            stats_.burning_area_m2 += area_[i];
        } else if (could_flare(i)) {
            ++stats_.glowing;
        }
    }
}

Aabb FireField::burning_bounds() const {
    Aabb b;
    for (std::uint32_t i = 0; i < centre_.size(); ++i)
        if (burning_[i]) b.add(centre_[i]);
    return b;
}

Aabb FireField::burning_bounds(const std::vector<bool>& surfaces) const {
    Aabb b;
    for (std::uint32_t i = 0; i < centre_.size(); ++i)
        if (burning_[i] && surface_[i] < surfaces.size() && surfaces[surface_[i]]) b.add(centre_[i]);
    return b;
}

bool FireField::out(const std::vector<bool>& surfaces) const {
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        if (surface_[i] >= surfaces.size() || !surfaces[surface_[i]]) continue;
        if (burning_[i]) return false;
        if (could_flare(i)) return false;
    }
    return true;
}

bool FireField::could_flare(std::uint32_t i) const {
    if (fuel_[i] <= 0.0f || class_[i] == FireClass::F) return false;
    return heat_[i] > (class_[i] == FireClass::A ? params_.rekindle_heat : params_.ignition_heat);
}

std::uint32_t FireField::knock_down_surface(std::uint32_t surface) {
    std::uint32_t changed = 0;
    for (std::uint32_t i = 0; i < centre_.size(); ++i)
        if (surface_[i] == surface && burning_[i]) {
            knock_down(i);
            ++changed;
        }
    return changed;
}

std::uint32_t FireField::ignite_surface(std::uint32_t surface) {
    std::uint32_t changed = 0;
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        if (surface_[i] != surface || burning_[i] || fuel_[i] <= 0.0f) continue;
        burning_[i] = 1;
        heat_[i] = std::max(heat_[i], 0.8f);
        glow_s_[i] = blanket_s_[i] = agent_[i] = 0.0f;
        ++changed;
    }
    if (changed > 0) {
        ++stats_.rekindles;
        stats_stale_ = true;
    }
    return changed;
}

std::uint32_t FireField::ignite_within(vec3 centre, float radius) {
    std::uint32_t lit = 0;
    for (std::uint32_t i = 0; i < centre_.size(); ++i) {
        if (burning_[i] || fuel_[i] <= 0.0f || glm::length(centre_[i] - centre) > radius) continue;
        burning_[i] = 1;
        heat_[i] = std::max(heat_[i], 0.8f);
        glow_s_[i] = blanket_s_[i] = 0.0f;
        ++stats_.ignitions;
        ++lit;
    }
    stats_stale_ = stats_stale_ || lit > 0;
    return lit;
}

bool FireField::surface_burning(std::uint32_t surface) const {
    for (std::uint32_t i = 0; i < centre_.size(); ++i)
        if (surface_[i] == surface && burning_[i]) return true;
    return false;
}

std::uint64_t FireField::state_hash() const {
    StateHasher h;
    h.span(std::span<const float>(heat_)).span(std::span<const float>(fuel_)).span(std::span<const float>(agent_));
    h.span(std::span<const std::uint8_t>(burning_)).value(stats_.rekindles).value(stats_.flashbacks).value(stats_.ignitions);
    return h.digest();
}

}  // namespace cave::training
