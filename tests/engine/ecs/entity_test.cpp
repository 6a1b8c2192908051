#include "cave/ecs/entity.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace cave {

TEST(EntityRegistry, CreatesDistinctLiveHandles) {
    EntityRegistry r;
    const Entity a = r.create(), b = r.create();
    EXPECT_NE(a, b);
    EXPECT_TRUE(r.alive(a));
    EXPECT_TRUE(r.alive(b));
    EXPECT_EQ(r.alive_count(), 2u);
    EXPECT_FALSE(r.alive(null_entity));
}

TEST(EntityRegistry, StaleHandlesAreDetectedAfterReuse) {
    EntityRegistry r;
    const Entity a = r.create();
    EXPECT_TRUE(r.destroy(a));
    EXPECT_FALSE(r.alive(a));
    EXPECT_FALSE(r.destroy(a));  // double destroy is a no-op
    const Entity b = r.create();
    EXPECT_EQ(b.index, a.index);  // the slot is reused...
    EXPECT_NE(b.generation, a.generation);  // ...under a new generation
    EXPECT_FALSE(r.alive(a));
    EXPECT_TRUE(r.alive(b));
    EXPECT_EQ(r.at(b.index), b);
}

TEST(EntityRegistry, ASlotAtTheLastGenerationIsRetiredNotWrapped) {
    EntityRegistry r;
    const Entity a = r.create();
    r.force_generation_for_testing(a.index, std::numeric_limits<std::uint32_t>::max());
    const Entity at_max{a.index, std::numeric_limits<std::uint32_t>::max()};
    ASSERT_TRUE(r.alive(at_max));
    EXPECT_TRUE(r.destroy(at_max));
    const Entity next = r.create();
    EXPECT_NE(next.index, a.index);  // never handed out again
    EXPECT_EQ(r.alive_count(), 1u);
}

TEST(EntityRegistry, OutOfRangeHandlesAreDead) {
    EntityRegistry r;
    EXPECT_FALSE(r.alive(Entity{1000, 0}));
    EXPECT_EQ(r.at(1000), null_entity);
}

}  // namespace cave
