#pragma once
// The scenario's building as the smoke model sees it (docs/fire.md): the scenario's smoke
// rooms, the openings its walls have (each found by looking either side of it; a door in
// one makes it follow the door's swing, shut it leaks through the gaps), the openings the
// smoke section adds (a stair opening), every room's leak to the outside; and each burnable
// surface's heat release, its HRR knocked down with the fire field's cells: the share of
// the surface's intensity still burning, against the most it has burnt at. A scenario
// without a smoke section has no rooms: its fires' heat release is still followed.
#include <cstdint>
#include <vector>

#include "cave/fire_dynamics/zone_model.hpp"
#include "cave/training/building.hpp"
#include "cave/training/fire_field.hpp"
#include "cave/training/scenario.hpp"

namespace cave::training {

// What a person at a point breathes and sees.
struct SmokeAtPoint {
    int room = -1;  // the smoke room; -1: outside every room (clear air)
    bool in_smoke = false;  // above the layer's interface
    double layer_height_m = 0;  // the interface above the room's floor
    double floor_y = 0;
    double temp_c = 20, co_ppm = 0, soot_kg_m3 = 0;  // where the point is
    double visibility_m = 50;  // Jin, reflecting objects (K = 3)
    double radiant_kw_m2 = 0;  // from the hot layer above, under it
};

class BuildingSmoke {
public:
    // Throws ConfigError naming the scenario's file and /smoke for a building the model
    // cannot take (a room with no way out, an opening outside its rooms' heights).
    BuildingSmoke(const Scenario& scenario, const Building& building);

    // The fire had been burning `seconds` before the session: the surfaces burning now
    // release heat as they grew over that time, the doors standing as they are.
    void preburn(double seconds, const FireField& fire, const Building& building);
    void step(double dt, const FireField& fire, const Building& building);

    const fire::ZoneModel& zone() const { return zone_; }
    double total_hrr_kw() const;  // as the fires burn: in a room, no more than its O2 lets them
    // What the surface's design fire would give (before the O2 limit).
    double surface_hrr_kw(std::size_t surface) const { return items_.at(surface).hrr_kw(); }
    SmokeAtPoint at(vec3 p) const;
    // The share of the air that reaches a surface's flames, 0..1 (a blanket over a pan).
    void set_oxygen_access(std::size_t surface, double access);
    // Heat a surface releases beyond its design fire, kW (a flare-up's fireball): in the
    // zone model's fire from the next step, and in total_hrr_kw().
    void set_extra_hrr_kw(std::size_t surface, double kw);
    std::uint64_t state_hash() const;
    // Which door an opening follows (for tests and docs), by opening index; -1: none.
    int vent_door(std::size_t vent) const { return vent_door_.at(vent); }

    struct Parts;  // what the constructor finds in the scenario (defined with it)

private:
    BuildingSmoke(const Scenario& scenario, Parts&& parts);
    void release(double dt, const std::vector<float>& shares);
    void follow_doors(const Building& building);  // each door's opening open as far as it swung

    fire::ZoneModel zone_;
    std::vector<fire::HeatRelease> items_;  // per burnable surface
    std::vector<int> surface_fire_;  // the zone model's fire per surface; -1: outside every room
    std::vector<float> surface_peak_;  // the most intensity each surface has burnt at
    std::vector<int> vent_door_;
    std::vector<float> shares_;  // per step: each surface's share still burning (scratch)
    std::vector<double> extra_kw_;  // per surface
};

}  // namespace cave::training
