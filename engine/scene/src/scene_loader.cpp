#include "cave/scene/scene_loader.hpp"

#include <list>
#include <map>
#include <memory>

#include "cave/scene/components.hpp"
#include "cave/scene/gltf_import.hpp"
#include "cave/scene/primitives.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

struct SceneLoader::Context {
    std::string file;
    std::filesystem::path base_dir;
    const Json* prefabs = nullptr;  // the scene's "prefabs" object, if any
    std::string prefabs_path;
    std::list<JsonDocument> merged;  // prefab instances after overrides (stable addresses)
    std::vector<Entity> created;
    std::vector<std::filesystem::path> prefab_files;
};

namespace {

constexpr int max_prefab_depth = 16;

void read_transform(const ConfigNode& n, Transform& t) {
    n.expect_only({"position", "rotation", "rotation_euler_deg", "scale"});
    if (auto p = n.find("position")) t.set_position(p->as_vec3());
    if (n.has("rotation") && n.has("rotation_euler_deg")) n["rotation_euler_deg"].fail("give either rotation or rotation_euler_deg, not both");
    if (auto r = n.find("rotation")) t.set_rotation(r->as_quat());
    // Euler angles in degrees, applied X, then Y, then Z (intrinsic), as Unity's inspector shows them.
    if (auto r = n.find("rotation_euler_deg")) t.set_rotation(quat(glm::radians(r->as_vec3())));
    if (auto s = n.find("scale")) t.set_scale(s->is_number() ? vec3(s->as_float()) : s->as_vec3());
}

Camera read_camera(const ConfigNode& n) {
    n.expect_only({"projection", "yfov_deg", "aspect", "znear", "zfar", "xmag", "ymag", "primary"});
    Camera c;
    const std::string projection = n.get_or<std::string>("projection", "perspective");
    if (projection == "perspective") c.projection = Camera::Projection::perspective;
    else if (projection == "orthographic") c.projection = Camera::Projection::orthographic;
    else n["projection"].fail("expected \"perspective\" or \"orthographic\", got \"" + projection + "\"");
    c.yfov = glm::radians(n.positive_or("yfov_deg", 60.0f));
    if (c.yfov >= glm::radians(180.0f)) n["yfov_deg"].fail("field of view must be below 180 degrees");
    c.aspect = n.get_or<float>("aspect", 0.0f);
    c.znear = n.positive_or("znear", 0.1f);
    c.zfar = n.get_or<float>("zfar", 1000.0f);
    if (c.zfar != 0.0f && c.zfar <= c.znear) n["zfar"].fail("zfar must be greater than znear (or 0 for infinite)");
    c.xmag = n.positive_or("xmag", 1.0f);
    c.ymag = n.positive_or("ymag", 1.0f);
    c.primary = n.get_or<bool>("primary", false);
    return c;
}

Light read_light(const ConfigNode& n) {
    n.expect_only({"type", "color", "intensity", "range", "inner_cone_deg", "outer_cone_deg"});
    Light l;
    const std::string type = n.get_or<std::string>("type", "directional");
    if (type == "directional") l.type = Light::Type::directional;
    else if (type == "point") l.type = Light::Type::point;
    else if (type == "spot") l.type = Light::Type::spot;
    else n["type"].fail("expected \"directional\", \"point\" or \"spot\", got \"" + type + "\"");
    l.color = n.get_or<vec3>("color", vec3(1.0f));
    l.intensity = n.get_or<float>("intensity", 1.0f);
    l.range = n.get_or<float>("range", 0.0f);
    l.inner_cone = glm::radians(n.get_or<float>("inner_cone_deg", 0.0f));
    l.outer_cone = glm::radians(n.get_or<float>("outer_cone_deg", 45.0f));
    return l;
}

Material read_material(const ConfigNode& n) {
    n.expect_only({"name", "base_color", "metallic", "roughness", "emissive", "double_sided", "alpha_mode"});
    Material m;
    m.name = n.get_or<std::string>("name", "");
    m.metallic = 0.0f;  // scene-authored materials default to a plain dielectric
    m.roughness = 0.5f;
    if (auto c = n.find("base_color")) m.base_color_factor = c->size() == 3 ? vec4(c->as_vec3(), 1.0f) : c->as_vec4();
    m.metallic = n.get_or<float>("metallic", m.metallic);
    m.roughness = n.get_or<float>("roughness", m.roughness);
    m.emissive = n.get_or<vec3>("emissive", vec3(0.0f));
    m.double_sided = n.get_or<bool>("double_sided", false);
    const std::string alpha = n.get_or<std::string>("alpha_mode", "opaque");
    if (alpha == "opaque") m.alpha_mode = AlphaMode::opaque;
    else if (alpha == "mask") m.alpha_mode = AlphaMode::mask;
    else if (alpha == "blend") m.alpha_mode = AlphaMode::blend;
    else n["alpha_mode"].fail("expected \"opaque\", \"mask\" or \"blend\", got \"" + alpha + "\"");
    return m;
}

AudioSource read_audio_source(const ConfigNode& n) {
    n.expect_only({"clip", "gain", "pitch", "loop", "spatial", "play_on_start", "stream", "bus", "reference_distance", "max_distance", "rolloff",
                   "cone_inner_deg", "cone_outer_deg", "cone_outer_gain"});
    AudioSource a;
    a.clip = n.get<std::string>("clip");
    a.gain = n.get_or<float>("gain", 1.0f);
    a.pitch = n.positive_or("pitch", 1.0f);
    a.loop = n.get_or<bool>("loop", false);
    a.spatial = n.get_or<bool>("spatial", true);
    a.play_on_start = n.get_or<bool>("play_on_start", true);
    a.stream = n.get_or<bool>("stream", false);
    a.bus = n.get_or<std::string>("bus", "effects");
    if (a.bus != "effects" && a.bus != "voice" && a.bus != "ambience") n["bus"].fail("expected \"effects\", \"voice\" or \"ambience\"");
    a.reference_distance = n.positive_or("reference_distance", 1.0f);
    a.max_distance = n.positive_or("max_distance", 100.0f);
    a.rolloff = n.get_or<float>("rolloff", 1.0f);
    if (a.rolloff < 0) n["rolloff"].fail("expected a rolloff >= 0");
    a.cone_inner_deg = n.get_or<float>("cone_inner_deg", 360.0f);
    a.cone_outer_deg = n.get_or<float>("cone_outer_deg", 360.0f);
    a.cone_outer_gain = n.get_or<float>("cone_outer_gain", 0.0f);
    if (a.cone_inner_deg < 0 || a.cone_inner_deg > 360) n["cone_inner_deg"].fail("expected degrees 0..360");
    if (a.cone_outer_deg < a.cone_inner_deg || a.cone_outer_deg > 360) n["cone_outer_deg"].fail("expected degrees from cone_inner_deg to 360");
    if (a.cone_outer_gain < 0 || a.cone_outer_gain > 1) n["cone_outer_gain"].fail("expected a gain 0..1");
    return a;
}

}  // namespace

MeshHandle SceneLoader::primitive_mesh(const ConfigNode& node, const std::string& name) {
    const std::filesystem::path key = "primitive:" + name;
    if (auto cached = assets_.find_cached<MeshHandle>(key)) return *cached;
    auto primitive = make_primitive(name);
    if (!primitive) node.fail("unknown built-in mesh \"" + name + "\" (cube, plane, sphere)");
    Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(std::move(*primitive));
    compute_bounds(mesh);
    const MeshHandle h = assets_.add(std::move(mesh));
    assets_.cache(key, std::make_shared<MeshHandle>(h));
    return h;
}

Entity SceneLoader::build_entity(Context& ctx, const ConfigNode& in, Entity parent, int prefab_depth) {
    in.expect_object();
    if (auto prefab = in.find("prefab")) {
        in.expect_only({"prefab", "name", "overrides"});
        if (prefab_depth >= max_prefab_depth)
            prefab->fail("prefabs nest deeper than " + std::to_string(max_prefab_depth) + " (a prefab that uses itself?)");
        const std::string name = prefab->as_string();
        JsonDocument source;
        std::string source_path;
        if (name.size() > 5 && name.ends_with(".json")) {
            source = load_json_file(ctx.base_dir / name);  // a prefab file holds one entity object
            std::error_code ec;
            ctx.prefab_files.push_back(std::filesystem::weakly_canonical(ctx.base_dir / name, ec));
        } else {
            if (!ctx.prefabs || !ctx.prefabs->contains(name)) prefab->fail("no prefab named \"" + name + "\" in this scene's \"prefabs\"");
            source = JsonDocument{ctx.file, ctx.prefabs->at(name)};
            source_path = ctx.prefabs_path + "/" + name;
        }
        if (!source.root.is_object()) ConfigNode(source.root, source.file, source_path).fail_expected("an entity object");
        if (auto overrides = in.find("overrides")) {
            overrides->expect_object();
            source.root.merge_patch(overrides->json());  // RFC 7386: objects merge, arrays replace, null deletes
        }
        if (auto n = in.find("name")) source.root["name"] = n->as_string();
        // Errors inside the instance point at the instance, marked with the prefab name.
        source.file = ctx.file;
        ctx.merged.push_back(std::move(source));
        const ConfigNode merged(ctx.merged.back().root, ctx.file, in.path() + "[prefab " + name + "]");
        return build_entity(ctx, merged, parent, prefab_depth + 1);
    }

    std::vector<std::string_view> allowed{"name", "transform", "camera", "light", "mesh_renderer", "audio_source", "behaviours", "model", "children"};
    if (components_)
        for (const auto& [key, reader] : components_->readers()) allowed.push_back(key);
    in.expect_only(allowed);
    const Entity e = world_.create();
    ctx.created.push_back(e);
    world_.add<Name>(e, in.get_or<std::string>("name", "Entity"));
    auto& transform = world_.add<Transform>(e);
    if (auto t = in.find("transform")) read_transform(*t, transform);
    if (!parent.is_null()) set_parent(world_, e, parent);

    if (auto c = in.find("camera")) world_.add<Camera>(e, read_camera(*c));
    if (auto l = in.find("light")) world_.add<Light>(e, read_light(*l));
    if (auto a = in.find("audio_source")) world_.add<AudioSource>(e, read_audio_source(*a));
    if (auto mr = in.find("mesh_renderer")) {
        mr->expect_only({"mesh", "material", "visible"});
        MeshRenderer r;
        r.mesh = primitive_mesh((*mr)["mesh"], mr->get<std::string>("mesh"));
        if (auto m = mr->find("material")) r.material_override = assets_.add(read_material(*m));
        r.visible = mr->get_or<bool>("visible", true);
        world_.add<MeshRenderer>(e, r);
    }
    if (auto list = in.find("behaviours")) {
        Behaviour b;
        for (const ConfigNode& item : list->elements()) {
            item.expect_object();
            b.scripts.push_back(behaviours_.create(item.get<std::string>("type"), item));
        }
        world_.add<Behaviour>(e, std::move(b));
    }
    if (auto m = in.find("model")) {
        std::string path;
        std::optional<ConfigNode> animation;
        bool loop = true;
        float speed = 1.0f;
        if (m->is_string()) {
            path = m->as_string();
        } else {
            m->expect_only({"path", "animation", "loop", "speed"});
            path = m->get<std::string>("path");
            animation = m->find("animation");
            loop = m->get_or<bool>("loop", true);
            speed = m->get_or<float>("speed", 1.0f);
        }
        std::shared_ptr<const GltfModel> model;
        try {
            model = load_gltf_cached(ctx.base_dir / path, assets_);
        } catch (const ConfigError& error) {
            // Say which scene field pulled the model in, and keep the model's own message.
            (m->is_string() ? *m : (*m)["path"]).fail(std::string("cannot load model: ") + error.what());
        }
        const GltfInstance instance = instantiate_gltf(world_, *model, e);
        for (Entity n : instance.node_entities) {
            if (!n.is_null()) ctx.created.push_back(n);
        }
        // By default the first animation plays; "animation": null turns it off.
        std::optional<std::size_t> clip;
        if (!model->animations.empty()) clip = 0;
        if (animation) {
            if (animation->json().is_null()) clip.reset();
            else if (animation->is_string()) {
                clip.reset();
                for (std::size_t i = 0; i < model->animations.size(); ++i) {
                    if (assets_.get(model->animations[i]).name == animation->as_string()) clip = i;
                }
                if (!clip) animation->fail("the model has no animation named \"" + animation->as_string() + "\"");
            } else {
                const auto index = animation->as_uint32();
                if (index >= model->animations.size()) animation->fail("the model has " + std::to_string(model->animations.size()) + " animations");
                clip = index;
            }
        }
        if (clip) {
            Animator& a = add_animator(world_, e, *model, instance, *clip);
            a.loop = loop;
            a.speed = speed;
        }
    }
    if (components_) {
        for (const auto& [key, reader] : components_->readers())
            if (auto value = in.find(key)) reader(world_, assets_, e, *value, ctx.base_dir);
    }
    if (auto children = in.find("children")) {
        for (const ConfigNode& child : children->elements()) build_entity(ctx, child, e, prefab_depth);
    }
    return e;
}

Material read_scene_material(const ConfigNode& node) { return read_material(node); }

Entity SceneLoader::instantiate(const ConfigNode& entity, const std::filesystem::path& base_dir, Entity parent) {
    Context ctx;
    ctx.file = entity.file();
    ctx.base_dir = base_dir;
    try {
        return build_entity(ctx, entity, parent, 0);
    } catch (...) {
        for (auto it = ctx.created.rbegin(); it != ctx.created.rend(); ++it) world_.destroy(*it);
        throw;
    }
}

LoadedScene SceneLoader::load(const JsonDocument& doc, const std::filesystem::path& base_dir) {
    Context ctx;
    ctx.file = doc.file;
    ctx.base_dir = base_dir;
    LoadedScene scene;
    scene.file = doc.file;
    try {
        const ConfigNode root(doc);
        root.expect_object();
        root.expect_only({"name", "description", "prefabs", "entities"});
        scene.name = root.get_or<std::string>("name", std::filesystem::path(doc.file).stem().string());
        if (auto prefabs = root.find("prefabs")) {
            prefabs->expect_object();
            ctx.prefabs = &prefabs->json();
            ctx.prefabs_path = prefabs->path();
        }
        for (const ConfigNode& entity : root["entities"].elements()) scene.roots.push_back(build_entity(ctx, entity, null_entity, 0));
    } catch (...) {
        for (auto it = ctx.created.rbegin(); it != ctx.created.rend(); ++it) world_.destroy(*it);
        throw;
    }
    scene.entities = std::move(ctx.created);
    scene.prefab_files = std::move(ctx.prefab_files);
    return scene;
}

LoadedScene SceneLoader::load_file(const std::filesystem::path& path) { return load(load_json_file(path), path.parent_path()); }

}  // namespace cave
