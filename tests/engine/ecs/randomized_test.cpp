// Random create/destroy/add/remove/get operations under a seed, checked step by step
// against a deliberately simple reference model (std::map).
#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <vector>

#include "cave/core/rng.hpp"
#include "cave/ecs/world.hpp"

namespace cave {

namespace {
struct A {
    std::uint32_t value;
};
struct B {
    std::uint64_t value;
};

struct ModelEntity {
    std::optional<std::uint32_t> a;
    std::optional<std::uint64_t> b;
};

std::uint64_t key(Entity e) { return (std::uint64_t{e.index} << 32) | e.generation; }
}  // namespace

class EcsRandomized : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(EcsRandomized, MatchesReferenceModel) {
    Pcg32 rng = Pcg32::from_seed(GetParam());
    World world;
    std::map<std::uint64_t, ModelEntity> model;
    std::vector<Entity> live;
    std::vector<Entity> dead;  // stale handles must never come back to life
    const int operations = 20000;

    for (int op = 0; op < operations; ++op) {
        const std::uint32_t kind = rng.bounded(100);
        if (live.empty() || kind < 20) {
            const Entity e = world.create();
            ASSERT_FALSE(model.count(key(e))) << "handle reused while alive";
            for (Entity d : dead) ASSERT_NE(d, e) << "stale handle reissued";
            model[key(e)] = {};
            live.push_back(e);
            continue;
        }
        const std::size_t pick = rng.bounded(static_cast<std::uint32_t>(live.size()));
        const Entity e = live[pick];
        ModelEntity& m = model.at(key(e));
        if (kind < 30) {  // destroy
            ASSERT_TRUE(world.destroy(e));
            model.erase(key(e));
            live[pick] = live.back();
            live.pop_back();
            if (dead.size() < 256) dead.push_back(e);
        } else if (kind < 50) {  // add A (or check the double add is refused)
            const std::uint32_t v = rng.next_u32();
            if (m.a) {
                EXPECT_THROW(world.add<A>(e, v), std::logic_error);
            } else {
                world.add<A>(e, v);
                m.a = v;
            }
        } else if (kind < 65) {  // add or overwrite B
            const std::uint64_t v = rng.next_u64();
            if (auto* b = world.try_get<B>(e)) b->value = v;
            else world.add<B>(e, v);
            m.b = v;
        } else if (kind < 75) {  // remove A
            EXPECT_EQ(world.remove<A>(e), m.a.has_value());
            m.a.reset();
        } else if (kind < 80) {  // remove B
            EXPECT_EQ(world.remove<B>(e), m.b.has_value());
            m.b.reset();
        } else {  // get
            const A* a = world.try_get<A>(e);
            const B* b = world.try_get<B>(e);
            ASSERT_EQ(a != nullptr, m.a.has_value());
            ASSERT_EQ(b != nullptr, m.b.has_value());
            if (a) {
                ASSERT_EQ(a->value, *m.a);
            }
            if (b) {
                ASSERT_EQ(b->value, *m.b);
            }
        }

        // Periodic whole-state checks: counts, views, stale handles.
        if (op % 1000 == 999) {
            ASSERT_EQ(world.entity_count(), model.size());
            std::size_t both = 0, only_a = 0;
            for (const auto& [k, me] : model) {
                both += me.a && me.b;
                only_a += me.a.has_value();
            }
            std::size_t seen = 0;
            world.view<A, B>().each([&](Entity ve, A& a, B& b) {
                const ModelEntity& me = model.at(key(ve));
                ASSERT_EQ(a.value, *me.a);
                ASSERT_EQ(b.value, *me.b);
                ++seen;
            });
            ASSERT_EQ(seen, both);
            ASSERT_EQ(world.pool<A>().size(), only_a);
            for (Entity d : dead) {
                ASSERT_FALSE(world.alive(d));
                ASSERT_FALSE(world.has<A>(d));
                ASSERT_EQ(world.try_get<B>(d), nullptr);
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Seeds, EcsRandomized, ::testing::Values(1u, 42u, 2026u));

}  // namespace cave
