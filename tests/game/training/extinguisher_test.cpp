// The extinguisher and its spray: discharge, the locked lever, range, where the agent goes.
#include <gtest/gtest.h>

#include "cave/training/extinguisher.hpp"

namespace cave::training {
namespace {

TEST(Extinguisher, SixKilogramsInTwelveSeconds) {
    Extinguisher e(extinguisher_spec("powder-6kg"));
    e.pull_pin();
    double t = 0;
    while (e.discharge(true, 0.01f) > 0.0f) t += 0.01;
    EXPECT_NEAR(t, 12.0, 0.02);
    EXPECT_NEAR(e.remaining_kg(), 0.0, 1e-6);
    EXPECT_FALSE(e.discharging());
}

TEST(Extinguisher, LeverLockedWithThePinInAndNothingWhenFailed) {
    Extinguisher e(extinguisher_spec("powder-6kg"));
    EXPECT_EQ(e.discharge(true, 0.01f), 0.0f);
    e.pull_pin();
    e.set_failed(true);
    EXPECT_EQ(e.discharge(true, 0.01f), 0.0f);
    e.set_failed(false);
    EXPECT_GT(e.discharge(true, 0.01f), 0.0f);
    EXPECT_EQ(e.discharge(false, 0.01f), 0.0f);
}

TEST(Extinguisher, UnknownTypeNamesTheKnownOnes) {
    try {
        extinguisher_spec("halon");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("powder-6kg"), std::string::npos);
    }
}

// Spray horizontally from hip height over an empty field; where do particles land?
TEST(AgentSpray, PowderReachesAFewMetres) {
    FireField none({});
    const ExtinguisherSpec spec = extinguisher_spec("powder-6kg");
    AgentSpray spray(spec, 7);
    float farthest = 0;
    for (int k = 0; k < 300; ++k) {
        spray.step(0.01f, k < 100 ? spec.capacity_kg / spec.discharge_s * 0.01f : 0.0f, vec3(0, 1.1f, 0), vec3(0, 0, -1), 0.0f, none);
        for (const vec3& p : spray.positions()) farthest = std::max(farthest, -p.z);
    }
    EXPECT_EQ(spray.size(), 0u) << "everything landed or settled";
    EXPECT_GT(farthest, 3.0f);
    EXPECT_LT(farthest, 7.0f);
    EXPECT_NEAR(spray.account().used, 0.5, 0.01);
    EXPECT_NEAR(spray.account().wasted(), spray.account().used, 1e-9) << "nothing burns here";
}

TEST(AgentSpray, AimedAtTheBaseItPutsAFireOut) {
    BurnableSurface s;
    s.name = "bin";
    s.origin = vec3(-0.25f, 0.0f, -2.25f);
    s.u = vec3(0.5f, 0, 0);
    s.v = vec3(0, 0, -0.5f);
    FireField fire({s});
    for (std::uint32_t i = 0; i < fire.size(); ++i) fire.ignite(i);
    const ExtinguisherSpec spec = extinguisher_spec("powder-6kg");
    AgentSpray spray(spec, 3);
    Extinguisher e(spec);
    e.pull_pin();
    const vec3 nozzle(0, 1.0f, 0);
    const vec3 base(0, 0.1f, -2.5f);
    for (int k = 0; k < 300 && fire.burning(); ++k) spray.step(0.01f, e.discharge(true, 0.01f), nozzle, base - nozzle, 0.0f, fire);
    EXPECT_FALSE(fire.burning());
    while (spray.size() > 0) spray.step(0.01f, 0.0f, nozzle, base - nozzle, 0.0f, fire);  // what was still in the air lands
    EXPECT_GT(spray.account().on_base, 0.2 * spray.account().used);
    EXPECT_GT(spray.account().on_base, 4.0 * spray.account().on_tips);
}

TEST(AgentSpray, SameSeedSameSpray) {
    auto once = [] {
        FireField none({});
        AgentSpray spray(extinguisher_spec("co2-5kg"), 11);
        for (int k = 0; k < 100; ++k) spray.step(0.01f, 0.003f, vec3(0, 1, 0), vec3(0.1f, 0, -1), 0.0f, none);
        return spray.state_hash();
    };
    EXPECT_EQ(once(), once());
}

}  // namespace
}  // namespace cave::training
