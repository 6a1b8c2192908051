// The kitchen's pan of oil and fire blanket without a session: the oil's heat balance and
// what lights it, and the blanket laid over a pan by its tabs.
#include <gtest/gtest.h>

#include "cave/training/fire_blanket.hpp"
#include "cave/training/kitchen.hpp"
#include "cave/training/oil_pan.hpp"

namespace cave::training {
namespace {

OilEvent run(OilPan& pan, double seconds, const OilInputs& in, std::vector<OilEvent>* events = nullptr) {
    OilEvent last = OilEvent::none;
    for (int k = 0; k < static_cast<int>(seconds / 0.01 + 0.5); ++k) {
        const OilEvent e = pan.step(0.01, in);
        if (e != OilEvent::none) {
            last = e;
            if (events) events->push_back(e);
        }
    }
    return last;
}

TEST(OilPan, ABurningPanOnALiveStoveHeatsAndWithoutPowerHoldsItsHeat) {
    OilPan on(OilPanSpec{}), off(OilPanSpec{});
    OilInputs burning;
    burning.burning = true;
    run(on, 10, burning);
    burning.power_on = false;
    run(off, 10, burning);
    EXPECT_GT(on.temperature_c(), 395);  // the ring and the flames: about 2 K/s
    EXPECT_NEAR(off.temperature_c(), OilPanSpec{}.start_c, 5);  // the flames keep it hot
}

TEST(OilPan, CoveredItsFlamesStarveAndItCoolsBelowAutoignitionWithThePowerOff) {
    OilPan pan(OilPanSpec{});
    OilInputs in;
    in.power_on = false;
    in.blanket_cover = 1;
    in.burning = true;
    EXPECT_EQ(run(pan, OilPanSpec{}.smother_s + 0.01, in), OilEvent::smothered);
    EXPECT_LT(pan.oxygen_access(), 0.1);
    in.burning = false;
    EXPECT_EQ(run(pan, 30, in), OilEvent::none);
    EXPECT_TRUE(pan.safe());
    in.blanket_cover = 0;  // lifted once it is cool enough: nothing
    EXPECT_EQ(run(pan, 10, in), OilEvent::none);
}

TEST(OilPan, LiftedTooSoonItRekindlesAndLeftOnALiveStoveItReignitesUnderTheCover) {
    OilPan early(OilPanSpec{});
    OilInputs in;
    in.power_on = false;
    in.blanket_cover = 1;
    run(early, 1, in);  // covered a second: still above its autoignition
    in.blanket_cover = 0;
    EXPECT_EQ(run(early, OilPanSpec{}.reflash_s + 0.05, in), OilEvent::rekindled);

    OilPan live(OilPanSpec{});
    in.power_on = true;
    in.blanket_cover = 1;
    std::vector<OilEvent> events;
    run(live, 120, in, &events);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.front(), OilEvent::reignited);
    EXPECT_GE(live.temperature_c(), OilPanSpec{}.autoignition_c + OilPanSpec{}.reignite_margin_c);
    EXPECT_GT(live.oxygen_access(), 0.1);  // burning round the cover's edges
}

TEST(OilPan, WaterFlaresUpOnceAndWetChemicalSealsAndCools) {
    OilPan wet(OilPanSpec{});
    OilInputs in;
    in.water_kg = 0.002;  // a jet's particles, step by step
    in.burning = true;
    EXPECT_EQ(wet.step(0.01, in), OilEvent::none);
    EXPECT_EQ(wet.step(0.01, in), OilEvent::none);
    EXPECT_EQ(wet.step(0.01, in), OilEvent::flare_up);
    EXPECT_EQ(wet.step(0.01, in), OilEvent::none);  // once
    EXPECT_GT(wet.fireball_kw(0.1), 0.9 * OilPanSpec{}.flare_up_kw);
    EXPECT_EQ(wet.fireball_kw(OilPanSpec{}.flare_up_s), 0);

    OilPan sealed(OilPanSpec{});
    OilInputs chem;
    chem.power_on = false;
    chem.wet_chemical_kg = 0.01;
    const double before = sealed.temperature_c();
    for (int k = 0; k < 30; ++k) sealed.step(0.01, chem);
    EXPECT_TRUE(sealed.sealed());
    EXPECT_LT(sealed.temperature_c(), before - 50);
}

TEST(FireBlanket, TakenFromItsHolderAndLaidOverAPanItCoversTheRimAndStays) {
    // A pan (radius 0.14 m, rim at 0.97 m) on a stove box; the blanket's tabs lowered from
    // before the body to just behind the pan, then let go.
    KitchenSpec k;
    k.pan.rim_centre = vec3(0.0f, 0.97f, 0.0f);
    // The stove against a wall behind it (the tabs end against it).
    const std::vector<Aabb> solids{{vec3(-0.3f, 0.0f, -0.25f), vec3(0.3f, 0.9f, 0.3f)}, {vec3(-2.0f, 0.0f, -0.4f), vec3(2.0f, 2.5f, -0.25f)}};
    FireBlanket blanket(k.blanket, kitchen_colliders(k, solids, 0.0f));
    EXPECT_EQ(blanket.cover(k.pan.rim_centre, k.pan.radius), 0.0);  // in its holder
    vec3 hand(0.0f, 1.1f, 1.25f);
    blanket.take(hand, vec3(0.0f, 0.2f, -1.0f));
    EXPECT_EQ(blanket.state(), FireBlanket::State::held);
    // Walking up to the stove with it held before the body, lowering it over the pan.
    for (int s = 0; s <= 250; ++s) {
        hand.z = 1.25f - 0.63f * std::min(1.0f, static_cast<float>(s) / 120.0f);
        const float pitch = 0.2f - 0.46f * std::min(1.0f, static_cast<float>(s) / 200.0f);
        blanket.step(0.01f, hand, vec3(0.0f, std::sin(pitch), -std::cos(pitch)));
    }
    EXPECT_EQ(blanket.cover(k.pan.rim_centre, k.pan.radius), 1.0);
    blanket.release();
    for (int s = 0; s < 300; ++s) blanket.step(0.01f, hand, vec3(0, 0, -1));
    EXPECT_EQ(blanket.state(), FireBlanket::State::laid);
    EXPECT_EQ(blanket.cover(k.pan.rim_centre, k.pan.radius), 1.0);
    for (const vec3& p : blanket.particles().position) {
        EXPECT_FALSE(std::abs(p.x) < 0.3f && std::abs(p.z) < 0.25f && p.y < 0.9f) << "inside the stove";
        EXPECT_GE(p.y, 0.0f);
    }
}

}  // namespace
}  // namespace cave::training
