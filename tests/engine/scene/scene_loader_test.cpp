#include "cave/scene/scene_loader.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "cave/scene/components.hpp"
#include "cave/scene/scene_systems.hpp"
#include "cave/scene/transform.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

class SceneLoaderTest : public ::testing::Test {
protected:
    std::filesystem::path dir_ = test::output_dir(std::string("scene_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    World world_;
    AssetStore assets_;
    BehaviourRegistry behaviours_ = BehaviourRegistry::with_builtins();

    std::filesystem::path write(const std::string& name, const std::string& text) {
        const auto p = dir_ / name;
        std::ofstream(p) << text;
        return p;
    }
    LoadedScene load(const std::string& text) { return SceneLoader(world_, assets_, behaviours_).load_file(write("scene.json", text)); }
    std::string error(const std::string& text) {
        try {
            load(text);
        } catch (const ConfigError& e) {
            return e.what();
        }
        return "(loaded)";
    }
    Entity find(const std::string& name) {
        Entity found;
        world_.view<Name>().each([&](Entity e, Name& n) {
            if (n.value == name) found = e;
        });
        return found;
    }
};

}  // namespace

TEST_F(SceneLoaderTest, LoadsComponentsChildrenAndPrefabs) {
    const LoadedScene scene = load(R"({
      "name": "Yard",
      "prefabs": {"crate": {"name": "Crate", "transform": {"scale": 2}, "mesh_renderer": {"mesh": "cube"}}},
      "entities": [
        {"name": "Cam", "transform": {"position": [0, 1, 5]}, "camera": {"yfov_deg": 50, "primary": true}},
        {"name": "Lamp", "light": {"type": "point", "color": [1, 0.5, 0], "intensity": 4, "range": 3}},
        {"prefab": "crate", "name": "Crate 1", "overrides": {"transform": {"position": [1, 0, 0]}}},
        {"prefab": "crate"},
        {"name": "Parent", "transform": {"position": [0, 2, 0]}, "children": [
          {"name": "Kid", "transform": {"position": [1, 0, 0]}, "audio_source": {"clip": "alarm", "loop": true}}
        ]},
        {"name": "Spinner", "behaviours": [{"type": "spin", "degrees_per_second": 90}]}
      ]})");
    EXPECT_EQ(scene.name, "Yard");
    EXPECT_EQ(scene.roots.size(), 6u);
    EXPECT_EQ(scene.entities.size(), 7u);
    update_world_transforms(world_);

    const Entity cam = find("Cam");
    ASSERT_TRUE(world_.has<Camera>(cam));
    EXPECT_NEAR(world_.get<Camera>(cam).yfov, glm::radians(50.0f), 1e-6f);
    EXPECT_TRUE(world_.get<Camera>(cam).primary);
    EXPECT_EQ(world_.get<Light>(find("Lamp")).type, Light::Type::point);

    // The prefab with overrides: scale from the prefab, position from the override.
    const Entity crate = find("Crate 1");
    EXPECT_EQ(world_.get<Transform>(crate).scale(), vec3(2));
    EXPECT_EQ(world_.get<Transform>(crate).position(), vec3(1, 0, 0));
    EXPECT_TRUE(world_.has<MeshRenderer>(find("Crate")));  // the plain instance keeps the prefab's name
    EXPECT_EQ(world_.get<MeshRenderer>(crate).mesh, world_.get<MeshRenderer>(find("Crate")).mesh);  // one cube mesh

    const Entity kid = find("Kid");
    EXPECT_EQ(world_.get<Transform>(kid).parent(), find("Parent"));
    EXPECT_EQ(world_.get<Transform>(kid).world_position(), vec3(1, 2, 0));
    EXPECT_TRUE(world_.get<AudioSource>(kid).loop);

    // The spin behaviour turns the entity at its rate.
    Schedule schedule;
    add_scene_systems(schedule, assets_);
    FixedStepClock clock;
    for (int i = 0; i < 100; ++i) schedule.run_frame(world_, clock, 10'000'000);  // 1 s
    const quat r = world_.get<Transform>(find("Spinner")).rotation();
    EXPECT_NEAR(glm::degrees(glm::angle(r)), 90.0f, 0.01f);
}

TEST_F(SceneLoaderTest, ModelsComeFromGltfWithTheirAnimation) {
    const auto model = test::shared_data("gltf/AnimatedTriangle.gltf");
    const LoadedScene scene = load(R"({"entities": [{"name": "Tri", "transform": {"position": [0, 0, -2]}, "model": ")" + model.string() +
                                   R"("}, {"name": "Still", "model": {"path": ")" + model.string() + R"(", "animation": null}}]})");
    EXPECT_EQ(scene.entities.size(), 4u);
    EXPECT_TRUE(world_.has<Animator>(find("Tri")));
    EXPECT_FALSE(world_.has<Animator>(find("Still")));
    EXPECT_EQ(assets_.mesh_count(), 1u);  // imported once, instanced twice
    update_world_transforms(world_);
    const auto kids = children_of(world_, find("Tri"));
    ASSERT_EQ(kids.size(), 1u);
    EXPECT_EQ(world_.get<Transform>(kids[0]).world_position(), vec3(0, 0, -2));
}

TEST_F(SceneLoaderTest, PrefabFilesAndNestedPrefabs) {
    write("lamp.json", R"({"name": "Lamp", "light": {"type": "point"}, "children": [{"prefab": "bulb"}]})");
    load(R"({"prefabs": {"bulb": {"name": "Bulb", "mesh_renderer": {"mesh": "sphere"}}},
             "entities": [{"prefab": "lamp.json", "overrides": {"light": {"intensity": 5}}}]})");
    const Entity lamp = find("Lamp");
    EXPECT_FLOAT_EQ(world_.get<Light>(lamp).intensity, 5.0f);
    EXPECT_EQ(world_.get<Light>(lamp).type, Light::Type::point);  // merged, not replaced
    EXPECT_EQ(children_of(world_, lamp).size(), 1u);
}

TEST_F(SceneLoaderTest, ErrorsNameTheFileAndField) {
    const std::string file = (dir_ / "scene.json").string();
    EXPECT_EQ(error(R"({"entities": [{"name": "A", "transform": {"position": [1, 2]}}]})"),
              file + ": /entities/0/transform/position: expected an array of 3 numbers, got an array of 2");
    EXPECT_EQ(error(R"({"entities": [{"camera": {"yfov_deg": -5}}]})"),
              file + ": /entities/0/camera/yfov_deg: expected a number more than zero, got a number (-5)");
    EXPECT_EQ(error(R"({"entities": [{"mesh_renderer": {"mesh": "teapot"}}]})"),
              file + ": /entities/0/mesh_renderer/mesh: unknown built-in mesh \"teapot\" (cube, plane, sphere)");
    EXPECT_EQ(error(R"({"entities": [{"behaviours": [{"type": "dance"}]}]})"),
              file + ": /entities/0/behaviours/0/type: unknown behaviour type \"dance\" (known: bob, spin)");
    EXPECT_EQ(error(R"({"entities": [{"prefab": "ghost"}]})"), file + ": /entities/0/prefab: no prefab named \"ghost\" in this scene's \"prefabs\"");
    EXPECT_EQ(error(R"({"entities": [{"nmae": "typo"}]})"),
              file +
                  ": /entities/0/nmae: unknown field \"nmae\" (allowed: name, transform, camera, light, mesh_renderer, "
                  "audio_source, behaviours, model, children)");
    EXPECT_EQ(error(R"({"entities": {}})"), file + ": /entities: expected an array, got an object");
    EXPECT_EQ(error(R"({"name": "x"})"), file + ": (root): missing required field \"entities\"");
    EXPECT_NE(error(R"({"prefabs": {"p": {"prefab": "p"}}, "entities": [{"prefab": "p"}]})").find("prefabs nest deeper than 16"), std::string::npos);
}

TEST_F(SceneLoaderTest, ErrorsInsidePrefabInstancesPointAtTheInstance) {
    const std::string e = error(R"({"prefabs": {"crate": {"mesh_renderer": {"mesh": "cube"}}},
        "entities": [{"name": "ok"}, {"prefab": "crate", "overrides": {"transform": {"scale": "big"}}}]})");
    EXPECT_NE(e.find("/entities/1[prefab crate]/transform/scale: expected an array of 3 numbers, got a string"), std::string::npos) << e;
}

TEST_F(SceneLoaderTest, ABadModelNamesTheSceneFieldAndTheModelsOwnError) {
    const std::string e = error(R"({"entities": [{"name": "A"}, {"model": "missing/truck.gltf"}]})");
    EXPECT_NE(e.find("/entities/1/model: cannot load model: "), std::string::npos) << e;
    EXPECT_NE(e.find("truck.gltf: (root): file not found"), std::string::npos) << e;
}

TEST_F(SceneLoaderTest, AFailedLoadLeavesNoEntitiesBehind) {
    const auto model = test::shared_data("gltf/Box.gltf");
    EXPECT_NE(
        error(R"({"entities": [{"name": "A", "children": [{"name": "B"}]}, {"model": ")" + model.string() + R"("}, {"light": {"type": "laser"}}]})"),
        "(loaded)");
    EXPECT_EQ(world_.entity_count(), 0u);
}

TEST_F(SceneLoaderTest, MissingAndMalformedSceneFiles) {
    SceneLoader loader(world_, assets_, behaviours_);
    try {
        loader.load_file(dir_ / "nope.json");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("nope.json: (root): cannot open file"), std::string::npos);
    }
    EXPECT_NE(error("{\"entities\": [").find("malformed JSON at line 1"), std::string::npos);
}

TEST_F(SceneLoaderTest, BundledDemoSceneLoads) {
    // Its banner is a soft_body, a component of the game's (game/visuals reads it): here
    // it is only accepted, so the scene module alone loads the rest.
    ComponentReaders game_components;
    game_components.add("soft_body", [](World&, AssetStore&, Entity, const ConfigNode&, const std::filesystem::path&) {});
    const LoadedScene scene = SceneLoader(world_, assets_, behaviours_, &game_components).load_file(test::content("scenes/demo.json"));
    EXPECT_EQ(scene.name, "Demo");
    EXPECT_GT(scene.entities.size(), 5u);
}

TEST_F(SceneLoaderTest, StateHashIsRepeatable) {
    const std::string text = R"({"entities": [{"name": "S", "behaviours": [{"type": "spin"}, {"type": "bob"}]}]})";
    auto run = [&](World& w) {
        AssetStore assets;
        SceneLoader(w, assets, behaviours_).load_file(write("hash.json", text));
        Schedule schedule;
        add_scene_systems(schedule, assets);
        FixedStepClock clock;
        for (int i = 0; i < 50; ++i) schedule.run_frame(w, clock, 16'666'667);
        return hash_scene_state(w);
    };
    World a, b;
    const auto ha = run(a);
    EXPECT_EQ(ha, run(b));
    World empty;
    EXPECT_NE(ha, hash_scene_state(empty));
}

// Components from modules above the scene: a registered key is read after the entity's own
// components (with its transform set), an unregistered one is an unknown field, and a
// reader's error unmakes everything the load created.
struct ReaderTestTag {
    float value = 0.0f;
    vec3 position{0.0f};
};

TEST_F(SceneLoaderTest, ComponentReadersAddTheirComponentsAndTheirErrorsUndoTheLoad) {
    ComponentReaders components;
    components.add("tag", [](World& w, AssetStore&, Entity e, const ConfigNode& n, const std::filesystem::path&) {
        n.expect_only({"value"});
        const float v = n.get<float>("value");
        if (v < 0.0f) n["value"].fail("must be zero or more");
        w.add<ReaderTestTag>(e, ReaderTestTag{v, w.get<Transform>(e).position()});
    });
    const auto load_with = [&](const std::string& text) {
        return SceneLoader(world_, assets_, behaviours_, &components).load_file(write("tagged.json", text));
    };
    const LoadedScene scene = load_with(R"({"entities": [{"name": "A", "transform": {"position": [1, 2, 3]}, "tag": {"value": 4}},
                                                         {"name": "B", "children": [{"name": "C", "tag": {"value": 5}}]}]})");
    ASSERT_EQ(scene.entities.size(), 3u);
    ASSERT_TRUE(world_.has<ReaderTestTag>(find("A")));
    EXPECT_EQ(world_.get<ReaderTestTag>(find("A")).value, 4.0f);
    EXPECT_EQ(world_.get<ReaderTestTag>(find("A")).position, vec3(1, 2, 3));
    EXPECT_FALSE(world_.has<ReaderTestTag>(find("B")));
    EXPECT_EQ(world_.get<ReaderTestTag>(find("C")).value, 5.0f);

    const std::size_t before = world_.entity_count();
    try {
        load_with(R"({"entities": [{"name": "D", "tag": {"value": 1}}, {"name": "E", "tag": {"value": -1}}]})");
        FAIL() << "a bad tag loaded";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("/entities/1/tag/value"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("must be zero or more"), std::string::npos) << e.what();
    }
    EXPECT_EQ(world_.entity_count(), before);  // D was unmade too
    // Without the readers, the key is a typo like any other.
    const std::string unknown = error(R"({"entities": [{"name": "F", "tag": {"value": 1}}]})");
    EXPECT_NE(unknown.find("unknown field \"tag\""), std::string::npos) << unknown;
    try {
        load_with(R"({"entities": [{"name": "G", "tagg": {}}]})");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("allowed: "), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("tag"), std::string::npos) << e.what();
    }
}

}  // namespace cave
