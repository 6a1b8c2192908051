// Soft bodies in scene files ("soft_body", docs/scene-format.md): the bundled scene's cloth
// and jelly block are placed by their transforms, fall, drape and land the same way on any
// thread count; bad soft bodies are errors naming the field.
#include "cave/visuals/soft_body_scene.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "cave/physics/soft_body.hpp"
#include "cave/scene/components.hpp"
#include "cave/session/session.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

SessionConfig soft_scene(double seconds, unsigned threads) {
    SessionConfig config;
    config.scene = test::content("scenes/soft-bodies.json");
    config.seconds = seconds;
    config.threads = threads;
    return config;
}

const SoftBody& body_named(Session& session, const std::string& name) {
    const SoftBody* found = nullptr;
    session.world().view<Name, SoftBody>().each([&](Name& n, SoftBody& b) {
        if (n.value == name) found = &b;
    });
    if (!found) throw std::runtime_error("no soft body " + name);
    return *found;
}

vec3 centroid(const SoftBody& b) {
    vec3 sum(0.0f);
    for (const vec3& p : b.system->particles.position) sum += p;
    return sum / static_cast<float>(b.system->particles.size());
}

}  // namespace

TEST(SoftBodyScene, TheBundledSceneDrapesAClothAndDropsAJellyTheSameOnAnyThreadCount) {
    Session session(soft_scene(1.5, 2));
    const SoftBody& cloth = body_named(session, "Tablecloth");
    const SoftBody& jelly = body_named(session, "Jelly");
    // The counts the specs ask for: a 30 x 30 cloth, a 5 x 5 x 5 block of voxels.
    EXPECT_EQ(cloth.system->particles.size(), 900u);
    EXPECT_EQ(cloth.surface.size(), 29u * 29u * 6u);
    EXPECT_EQ(jelly.system->particles.size(), 216u);
    EXPECT_EQ(jelly.system->volume.size(), 125u * 5u);
    EXPECT_EQ(jelly.surface.size(), 6u * 25u * 2u * 3u);  // the block's six faces, two triangles a voxel face
    // Placed by the entity's transform: the block's centre is the entity's position, the
    // cloth's the tablecloth's (its corner at -0.75, -0.75 in its own frame).
    EXPECT_NEAR(glm::length(centroid(jelly) - vec3(0.9f, 0.9f, 0.0f)), 0.0f, 1e-4f);
    EXPECT_NEAR(glm::length(centroid(cloth) - vec3(-0.8f, 1.3f, 0.0f)), 0.0f, 1e-4f);
    // Every surface triangle of the block faces away from its centre.
    const auto& x = jelly.system->particles.position;
    const vec3 c = centroid(jelly);
    for (std::size_t t = 0; t + 2 < jelly.surface.size(); t += 3) {
        const vec3 a = x[jelly.surface[t]], b = x[jelly.surface[t + 1]], d = x[jelly.surface[t + 2]];
        EXPECT_GT(glm::dot(glm::cross(b - a, d - a), (a + b + d) / 3.0f - c), 0.0f) << "triangle " << t / 3;
    }

    const SessionResult two = session.run();
    // The block fell onto the floor (its lowest corner on it, none through it) and kept its
    // size; the cloth lies over the ball (its highest point on the ball's top, 0.85 m).
    float jelly_low = 1e9f, cloth_high = -1e9f, cloth_low = 1e9f;
    for (const vec3& p : jelly.system->particles.position) jelly_low = std::min(jelly_low, p.y);
    for (const vec3& p : cloth.system->particles.position) {
        cloth_high = std::max(cloth_high, p.y);
        cloth_low = std::min(cloth_low, p.y);
    }
    EXPECT_NEAR(jelly_low, 0.0f, 0.03f);
    EXPECT_GT(centroid(jelly).y, 0.15f);
    EXPECT_NEAR(cloth_high, 0.85f, 0.05f);
    EXPECT_GT(cloth_low, -0.02f);

    EXPECT_EQ(Session(soft_scene(1.5, 1)).run().state_hash, two.state_hash);
    EXPECT_NE(Session(soft_scene(1.0, 1)).run().state_hash, two.state_hash);
}

TEST(SoftBodyScene, BadSoftBodiesNameTheField) {
    const auto dir = test::output_dir("soft_body_scene_errors");
    const ComponentReaders components = game_scene_components();
    const BehaviourRegistry behaviours = BehaviourRegistry::with_builtins();
    const auto error = [&](const std::string& entity) -> std::string {
        World world;
        AssetStore assets;
        const auto file = dir / "scene.json";
        std::ofstream(file) << R"({"entities": [)" << entity << "]}";
        try {
            SceneLoader(world, assets, behaviours, &components).load_file(file);
        } catch (const ConfigError& e) {
            EXPECT_EQ(world.entity_count(), 0u) << "a failed load leaves nothing behind";
            return e.what();
        }
        return "(loaded)";
    };
    const std::string cloth = R"("cloth": {"columns": 4, "rows": 4})";
    const auto expect = [&](const std::string& entity, const std::string& where, const std::string& what) {
        const std::string e = error(entity);
        EXPECT_NE(e.find(where), std::string::npos) << e;
        EXPECT_NE(e.find(what), std::string::npos) << e;
    };
    EXPECT_EQ(error(R"({"name": "ok", "soft_body": {)" + cloth + "}}"), "(loaded)");
    expect(R"({"soft_body": {}})", "/entities/0/soft_body", "exactly one of cloth or voxels");
    expect(R"({"soft_body": {)" + cloth + R"(, "voxels": {"dims": [1, 1, 1]}}})", "/entities/0/soft_body", "exactly one of cloth or voxels");
    expect(R"({"soft_body": {"cloth": {"columns": 1}}})", "/soft_body/cloth/columns", "at least 2");
    expect(R"({"soft_body": {"cloth": {"u": [1, 0, 0], "v": [2, 0, 0]}}})", "/soft_body/cloth", "span an area");
    expect(R"({"soft_body": {"cloth": {"mass": 0}}})", "/soft_body/cloth/mass", "more than zero");
    expect(R"({"soft_body": {"voxels": {"dims": [5, 5]}}})", "/soft_body/voxels/dims", "[i, j, k]");
    expect(R"({"soft_body": {"voxels": {"dims": [5, 0, 5]}}})", "/soft_body/voxels/dims/1", "1 to 1000");
    expect(R"({"soft_body": {"voxels": {"dims": [900, 900, 900]}}})", "/soft_body/voxels/dims", "particles");
    expect(R"({"soft_body": {"voxels": {"dims": [2, 2, 2], "shape": "cone"}}})", "/soft_body/voxels/shape", "\"box\" or \"ball\"");
    expect(R"({"soft_body": {)" + cloth + R"(, "colliders": [{"plane": {"normal": [0, 0, 0]}}]}})", "/colliders/0/plane/normal", "not be zero");
    expect(R"({"soft_body": {)" + cloth + R"(, "colliders": [{"sphere": {"centre": [0, 0, 0], "radius": 1}, "plane": {"normal": [0, 1, 0]}}]}})",
           "/colliders/0", "exactly one of plane, sphere or capsule");
    expect(R"({"soft_body": {)" + cloth + R"(, "colliders": [{"capsule": {"a": [0, 0, 0], "b": [0, 1, 0], "radius": -1}}]}})",
           "/colliders/0/capsule/radius", "more than zero");
    expect(R"({"soft_body": {)" + cloth + R"(, "settings": {"iterations": 0}}})", "/soft_body/settings/iterations", "1 to 1000");
    expect(R"({"soft_body": {)" + cloth + R"(, "settings": {"dt": -1}}})", "/soft_body/settings/dt", "more than zero");
    expect(R"({"soft_body": {)" + cloth + R"(, "compliance": {"stretch": -1}}})", "/soft_body/compliance/stretch", "zero or more");
    expect(R"({"soft_body": {)" + cloth + R"(, "solver": "gpu"}})", "/soft_body/solver", "\"colour_parallel\" or \"serial\"");
    expect(R"({"soft_body": {)" + cloth + R"(, "material": {"colour": [1, 0, 0]}}})", "/soft_body/material/colour", "unknown field");
    expect(R"({"soft_body": {)" + cloth + R"(, "stiffness": 1}})", "/soft_body/stiffness", "unknown field");
    expect(R"({"name": "parent", "children": [{"soft_body": {)" + cloth + "}}]}", "/children/0/soft_body", "top-level entity");
}

}  // namespace cave
