#include "cave/ecs/world.hpp"

#include <gtest/gtest.h>

#include <string>

namespace cave {

struct Position {
    float x = 0, y = 0;
};
struct Velocity {
    float dx = 0, dy = 0;
};
struct Tag {};
struct Label {
    std::string text;
};

TEST(World, AddGetRemoveComponents) {
    World w;
    const Entity e = w.create();
    w.add<Position>(e, 1.0f, 2.0f);
    EXPECT_TRUE(w.has<Position>(e));
    EXPECT_FALSE(w.has<Velocity>(e));
    EXPECT_FLOAT_EQ(w.get<Position>(e).y, 2.0f);
    w.get<Position>(e).x = 5;
    EXPECT_FLOAT_EQ(w.try_get<Position>(e)->x, 5.0f);
    EXPECT_EQ(w.try_get<Velocity>(e), nullptr);
    EXPECT_TRUE(w.remove<Position>(e));
    EXPECT_FALSE(w.remove<Position>(e));
    EXPECT_FALSE(w.has<Position>(e));
    EXPECT_THROW(w.get<Position>(e), std::logic_error);
}

TEST(World, DoubleAddAndDeadEntitiesAreErrors) {
    World w;
    const Entity e = w.create();
    w.add<Position>(e);
    EXPECT_THROW(w.add<Position>(e), std::logic_error);
    w.destroy(e);
    EXPECT_THROW(w.add<Position>(e), std::logic_error);
}

TEST(World, DestroyRemovesEveryComponentAndStaleHandlesMissThePools) {
    World w;
    const Entity a = w.create();
    w.add<Position>(a, 1.0f, 1.0f);
    w.add<Label>(a, "a");
    EXPECT_TRUE(w.destroy(a));
    EXPECT_FALSE(w.destroy(a));
    const Entity b = w.create();  // reuses a's slot
    ASSERT_EQ(b.index, a.index);
    w.add<Position>(b, 2.0f, 2.0f);
    EXPECT_FALSE(w.has<Position>(a));  // the stale handle does not see b's component
    EXPECT_EQ(w.try_get<Position>(a), nullptr);
    EXPECT_FALSE(w.has<Label>(b));
}

TEST(World, RemoveKeepsOtherComponentsIntact) {
    World w;
    std::vector<Entity> es;
    for (int i = 0; i < 10; ++i) {
        es.push_back(w.create());
        w.add<Position>(es.back(), static_cast<float>(i), 0.0f);
    }
    w.remove<Position>(es[3]);  // swap-with-last inside the pool
    w.remove<Position>(es[0]);
    for (int i = 0; i < 10; ++i) {
        if (i == 0 || i == 3) continue;
        EXPECT_FLOAT_EQ(w.get<Position>(es[static_cast<std::size_t>(i)]).x, static_cast<float>(i));
    }
    EXPECT_EQ(w.pool<Position>().size(), 8u);
}

TEST(View, VisitsEntitiesWithAllComponents) {
    World w;
    for (int i = 0; i < 100; ++i) {
        const Entity e = w.create();
        w.add<Position>(e, static_cast<float>(i), 0.0f);
        if (i % 3 == 0) w.add<Velocity>(e, 1.0f, 2.0f);
    }
    int visited = 0;
    w.view<Position, Velocity>().each([&](Entity, Position& p, Velocity& v) {
        p.x += v.dx;
        ++visited;
    });
    EXPECT_EQ(visited, 34);
    // The form without the entity.
    float sum = 0;
    w.view<Velocity>().each([&](Velocity& v) { sum += v.dy; });
    EXPECT_FLOAT_EQ(sum, 68.0f);
    EXPECT_EQ((w.view<Position, Velocity>().size_hint()), 34u);
}

TEST(View, EmptyWhenAPoolDoesNotExist) {
    World w;
    w.add<Position>(w.create());
    int visited = 0;
    w.view<Position, Tag>().each([&](Entity, Position&, Tag&) { ++visited; });
    EXPECT_EQ(visited, 0);
}

TEST(View, StructuralChangesToIteratedPoolsAreRejected) {
    World w;
    const Entity a = w.create(), b = w.create();
    w.add<Position>(a);
    w.add<Position>(b);
    w.add<Velocity>(a);
    EXPECT_THROW(w.view<Position>().each([&](Entity e, Position&) { w.remove<Position>(e); }), std::logic_error);
    EXPECT_THROW(w.view<Position>().each([&](Entity, Position&) { w.add<Position>(w.create()); }), std::logic_error);
    EXPECT_THROW(w.view<Position>().each([&](Entity e, Position&) { w.destroy(e); }), std::logic_error);
    EXPECT_TRUE(w.alive(a));
    EXPECT_TRUE(w.has<Velocity>(a));  // the rejected destroy left the entity whole
    // Pools the view does not walk may change.
    w.view<Position>().each([&](Entity e, Position&) {
        if (!w.has<Label>(e)) w.add<Label>(e, "seen");
    });
    EXPECT_EQ(w.pool<Label>().size(), 2u);
    EXPECT_FALSE(w.pool<Position>().locked());
}

TEST(View, DeferredCommandsApplyAtFlush) {
    World w;
    std::vector<Entity> es;
    for (int i = 0; i < 6; ++i) {
        es.push_back(w.create());
        w.add<Position>(es.back(), static_cast<float>(i), 0.0f);
    }
    w.view<Position>().each([&](Entity e, Position& p) {
        if (static_cast<int>(p.x) % 2 == 0) w.commands().destroy(e);
        else w.commands().add(e, Velocity{1, 1});
    });
    EXPECT_EQ(w.entity_count(), 6u);
    EXPECT_EQ(w.commands().size(), 6u);
    w.flush();
    EXPECT_EQ(w.entity_count(), 3u);
    EXPECT_EQ(w.pool<Velocity>().size(), 3u);
    EXPECT_TRUE(w.commands().empty());
}

TEST(View, CommandsRecordedDuringFlushAlsoRun) {
    World w;
    const Entity e = w.create();
    w.commands().call([&](World& world) { world.commands().add(e, Tag{}); });
    w.flush();
    EXPECT_TRUE(w.has<Tag>(e));
}

TEST(World, ResourcesByType) {
    World w;
    w.set_resource<int>(41) += 1;
    EXPECT_EQ(w.resource<int>(), 42);
    EXPECT_EQ(w.find_resource<double>(), nullptr);
    EXPECT_THROW(w.resource<double>(), std::logic_error);
    std::string external = "outside";
    w.set_resource_ref(external);
    EXPECT_EQ(&w.resource<std::string>(), &external);
}

TEST(World, MoveOnlyComponents) {
    World w;
    const Entity e = w.create(), f = w.create();
    w.add<std::unique_ptr<int>>(e, std::make_unique<int>(3));
    w.add<std::unique_ptr<int>>(f, std::make_unique<int>(4));
    w.remove<std::unique_ptr<int>>(e);
    EXPECT_EQ(*w.get<std::unique_ptr<int>>(f), 4);
}

}  // namespace cave
