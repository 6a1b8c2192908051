#include "cave/training/building_smoke.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cave/core/config.hpp"
#include "cave/core/hash.hpp"
#include "cave/fire_dynamics/gas.hpp"
#include "cave/fire_dynamics/tenability.hpp"

namespace cave::training {

struct BuildingSmoke::Parts {
    std::vector<fire::ZoneRoomSpec> rooms;
    std::vector<fire::ZoneVentSpec> vents;
    std::vector<fire::ZoneFireSpec> fires;
    std::vector<int> vent_door, surface_fire;
};

namespace {

using Parts = BuildingSmoke::Parts;

constexpr double door_gap_leak_m2 = 0.01;  // a shut door's gaps round its leaf

glm::dvec3 as_d(vec3 v) { return glm::dvec3(v); }

Parts build(const Scenario& scenario) {
    const SmokeSpec spec = scenario.smoke.value_or(SmokeSpec{});  // none: no rooms, the fires burn in the open
    Parts parts;
    for (const SmokeRoomSpec& r : spec.rooms) parts.rooms.push_back({r.name, as_d(r.min), as_d(r.max)});
    auto height_span = [&](int room) {
        if (room == fire::outside) return std::pair{-1e30, 1e30};
        const auto& r = parts.rooms[static_cast<std::size_t>(room)];
        return std::pair{r.min.y, r.max.y};
    };
    auto add_vent = [&](std::string name, int a, int b, double width, double bottom, double top, int door) {
        // Within both rooms' heights (a wall's opening may reach past a room's box).
        const auto [a_lo, a_hi] = height_span(a);
        const auto [b_lo, b_hi] = height_span(b);
        bottom = std::max({bottom, a_lo, b_lo});
        top = std::min({top, a_hi, b_hi});
        if (!(top > bottom + 0.01)) return;
        fire::ZoneVentSpec v{std::move(name), a, b, width, bottom, top, 1.0, 0.0};
        if (door >= 0) v.closed_leak_m2 = door_gap_leak_m2;
        parts.vents.push_back(v);
        parts.vent_door.push_back(door);
    };
    // The walls' openings: the rooms on either side, a door standing in it.
    for (const WallSegment& w : scenario.walls) {
        const vec2 along = glm::normalize(w.to - w.from);
        const vec2 normal(along.y, -along.x);
        for (const Opening& o : w.openings) {
            const vec2 centre = w.from + along * o.at;
            const float probe_y = w.base + std::min(o.height, w.height) / 2;
            const float reach = w.thickness / 2 + 0.25f;
            const vec2 pa = centre + normal * reach, pb = centre - normal * reach;
            const int a = fire::room_containing(parts.rooms, {pa.x, probe_y, pa.y}), b = fire::room_containing(parts.rooms, {pb.x, probe_y, pb.y});
            if (a == b) continue;  // both outside, or a wall inside one room
            int door = -1;
            std::string name = "opening at (" + std::to_string(centre.x) + ", " + std::to_string(centre.y) + ")";
            for (std::size_t d = 0; d < scenario.doors.size(); ++d) {
                const DoorSpec& ds = scenario.doors[d];
                const vec2 door_centre = vec2(ds.hinge.x, ds.hinge.z) + ds.closed_direction * (ds.width / 2);
                if (glm::length(door_centre - centre) < 0.35f && std::abs(ds.hinge.y - w.base) < 0.5f) {
                    door = static_cast<int>(d);
                    name = ds.name;
                }
            }
            add_vent(name, a, b, o.width, w.base, w.base + o.height, door);
        }
    }
    auto named = [&](const std::string& name) {
        if (name == "outside") return fire::outside;
        for (std::size_t i = 0; i < parts.rooms.size(); ++i)
            if (parts.rooms[i].name == name) return static_cast<int>(i);
        return fire::outside;  // cannot happen: the loader checked the names
    };
    for (std::size_t i = 0; i < spec.openings.size(); ++i) {
        const SmokeOpeningSpec& o = spec.openings[i];
        const int a = named(o.room_a), b = named(o.room_b);
        for (int r : {a, b}) {
            const auto [lo, hi] = height_span(r);
            if (static_cast<double>(o.bottom) < lo - 1e-3 || static_cast<double>(o.top) > hi + 1e-3)
                throw ConfigError(scenario.file.string(), "/smoke/openings/" + std::to_string(i),
                                  "the opening reaches outside the height of room \"" + parts.rooms[static_cast<std::size_t>(r)].name + "\"");
        }
        add_vent(o.name, a, b, o.width, o.bottom, o.top, -1);
    }
    for (std::size_t i = 0; i < parts.rooms.size(); ++i) {
        parts.vents.push_back(fire::ZoneModel::floor_leak(parts.rooms[i], static_cast<int>(i), spec.rooms[i].leak_m2.value_or(spec.leak_m2)));
        parts.vent_door.push_back(-1);
    }
    // A fire per burnable surface inside a room, at its centre.
    for (std::size_t s = 0; s < scenario.burnables.size(); ++s) {
        const BurnableSurface& b = scenario.burnables[s];
        const glm::dvec3 centre = as_d(b.origin + 0.5f * b.u + 0.5f * b.v);
        const int room = fire::room_containing(parts.rooms, centre + glm::dvec3(0, 0.01, 0));
        parts.surface_fire.push_back(room == fire::outside ? -1 : static_cast<int>(parts.fires.size()));
        if (room != fire::outside) parts.fires.push_back({b.name, room, centre, scenario.heat_release[s].fuel});
    }
    return parts;
}

fire::ZoneModel make_zone(const Scenario& scenario, const Parts& parts) {
    try {
        return fire::ZoneModel(parts.rooms, parts.vents, parts.fires, scenario.smoke ? scenario.smoke->plume : fire::PlumeModel::zukoski);
    } catch (const std::invalid_argument& e) {
        throw ConfigError(scenario.file.string(), "/smoke", e.what());
    }
}

}  // namespace

BuildingSmoke::BuildingSmoke(const Scenario& scenario, const Building&) : BuildingSmoke(scenario, build(scenario)) {}

BuildingSmoke::BuildingSmoke(const Scenario& scenario, Parts&& parts)
    : zone_(make_zone(scenario, parts)),
      surface_fire_(std::move(parts.surface_fire)),
      surface_peak_(scenario.burnables.size(), 0.0f),
      vent_door_(std::move(parts.vent_door)) {
    for (const SurfaceHeatRelease& h : scenario.heat_release) items_.emplace_back(h.design);
    extra_kw_.assign(items_.size(), 0.0);
}

void BuildingSmoke::set_oxygen_access(std::size_t surface, double access) {
    if (surface_fire_.at(surface) >= 0) zone_.set_fire_oxygen_access(static_cast<std::size_t>(surface_fire_[surface]), access);
}

void BuildingSmoke::set_extra_hrr_kw(std::size_t surface, double kw) { extra_kw_.at(surface) = std::max(0.0, kw); }

void BuildingSmoke::release(double dt, const std::vector<float>& shares) {
    for (std::size_t s = 0; s < items_.size(); ++s) {
        items_[s].step(dt, static_cast<double>(shares[s]));
        if (surface_fire_[s] >= 0) zone_.set_fire_hrr(static_cast<std::size_t>(surface_fire_[s]), items_[s].hrr_kw() + extra_kw_[s]);
    }
}

void BuildingSmoke::preburn(double seconds, const FireField& fire, const Building& building) {
    std::vector<float>& shares = shares_;
    shares.assign(items_.size(), 0.0f);
    for (std::uint32_t c = 0; c < fire.size(); ++c)
        if (fire.cell_burning(c)) shares[fire.cell_surface(c)] = 1.0f;
    follow_doors(building);
    constexpr double dt = 0.01;
    const auto steps = static_cast<long long>(std::llround(seconds / dt));
    for (long long k = 0; k < steps; ++k) {
        release(dt, shares);
        zone_.step(dt);
    }
}

void BuildingSmoke::step(double dt, const FireField& fire, const Building& building) {
    // Each surface's share still burning: its burning cells' intensity against the most it
    // has burnt at (the agent knocks cells down; a rekindle brings them back).
    // Per step, so the scratch is the object's (no allocation once sized).
    std::vector<float>& intensity = shares_;
    intensity.assign(items_.size(), 0.0f);
    for (std::uint32_t c = 0; c < fire.size(); ++c)
        if (fire.cell_burning(c)) intensity[fire.cell_surface(c)] += fire.intensity(c);
    for (std::size_t s = 0; s < items_.size(); ++s) {  // the intensity becomes the share, in place
        surface_peak_[s] = std::max(surface_peak_[s], intensity[s]);
        intensity[s] = surface_peak_[s] > 0 ? intensity[s] / surface_peak_[s] : 0.0f;
    }
    follow_doors(building);
    release(dt, shares_);
    zone_.step(dt);
}

void BuildingSmoke::follow_doors(const Building& building) {
    for (std::size_t v = 0; v < vent_door_.size(); ++v)
        if (vent_door_[v] >= 0) zone_.set_vent_open(v, static_cast<double>(building.door_open(static_cast<std::size_t>(vent_door_[v]))));
}

double BuildingSmoke::total_hrr_kw() const {
    // A surface in a room burns as its O2 lets it (the zone model's); one in the open as its curve.
    double q = 0;
    for (std::size_t s = 0; s < items_.size(); ++s)
        q += surface_fire_[s] >= 0 ? zone_.fire_hrr_kw(static_cast<std::size_t>(surface_fire_[s])) : items_[s].hrr_kw() + extra_kw_[s];
    return q;
}

SmokeAtPoint BuildingSmoke::at(vec3 p) const {
    SmokeAtPoint out;
    out.room = zone_.room_at(as_d(p));
    if (out.room < 0) return out;
    const fire::RoomConditions c = zone_.room(static_cast<std::size_t>(out.room));
    const fire::ZoneRoomSpec& room = zone_.room_spec(static_cast<std::size_t>(out.room));
    out.floor_y = room.min.y;
    out.layer_height_m = c.layer_height_m;
    out.in_smoke = static_cast<double>(p.y) > c.interface_y;
    const double temp_k = out.in_smoke ? c.upper_temp_k : c.lower_temp_k;
    out.temp_c = temp_k - fire::kelvin;
    out.co_ppm = out.in_smoke ? c.upper_co_ppm : c.lower_co_ppm;
    out.soot_kg_m3 = out.in_smoke ? c.upper_soot_kg_m3 : c.lower_soot_kg_m3;
    out.visibility_m = fire::visibility_m(out.soot_kg_m3);
    if (!out.in_smoke) {
        const double thickness = room.max.y - c.interface_y;
        out.radiant_kw_m2 = fire::layer_radiant_flux_kw_m2(c.upper_temp_k, fire::soot_emissivity(c.upper_soot_kg_m3, thickness));
    }
    return out;
}

std::uint64_t BuildingSmoke::state_hash() const {
    StateHasher h;
    h.value(zone_.state_hash());
    for (const fire::HeatRelease& item : items_) h.value(item.hrr_kw()).value(item.released_mj());
    for (float peak : surface_peak_) h.value(peak);  // (the extra heat is in the zone model's fires)
    return h.digest();
}

}  // namespace cave::training
