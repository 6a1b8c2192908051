// Shared by the forward vertex shaders: per-vertex and per-instance inputs, push
// constants and outputs. Included with GL_GOOGLE_include_directive.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_color;
layout(location = 4) in mat4 in_model;  // per instance, locations 4..7
layout(location = 8) in vec4 in_instance_color;
layout(location = 9) in uvec4 in_instance_extra;  // x: first joint matrix of a skinned instance

layout(push_constant) uniform Push {  // 128 bytes: the minimum every device guarantees
    mat4 view_projection;   // Vulkan clip space: y flip (and x flip) already applied
    vec4 camera_position;   // xyz
    vec4 base_color;
    vec4 emissive;          // rgb
    vec4 material;          // x metallic, y roughness, z unused, w alpha cutoff (ALPHA_MASK)
} pc;

layout(location = 0) out vec3 out_world_position;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec2 out_uv;
layout(location = 3) out vec4 out_color;
// VERTEX_LIGHTING only: ambient + (1 - metallic) * diffuse, and specular, per vertex.
layout(location = 4) out vec3 out_diffuse_light;
layout(location = 5) out vec3 out_specular_light;

#include "lighting.glsl"

// The cofactor matrix transforms normals correctly under non-uniform scale and needs
// no inverse (normalised in the fragment shader).
mat3 normal_matrix(mat4 m4) {
    mat3 m = mat3(m4);
    return mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
}

void emit(mat4 model, vec3 position, vec3 normal) {
    vec4 world = model * vec4(position, 1.0);
    out_world_position = world.xyz;
    out_normal = normal_matrix(model) * normal;
    out_uv = in_uv;
    out_color = in_color * in_instance_color;
    gl_Position = pc.view_projection * world;
    if (VERTEX_LIGHTING) {
        vec3 n = normalize(out_normal);
        LightSum sum = gather_lights(world.xyz, n, normalize(pc.camera_position.xyz - world.xyz), clamp(pc.material.y, 0.0, 1.0));
        out_diffuse_light = sum.ambient + (1.0 - clamp(pc.material.x, 0.0, 1.0)) * sum.diffuse;
        out_specular_light = sum.specular;
    } else {
        out_diffuse_light = vec3(0.0);
        out_specular_light = vec3(0.0);
    }
}
