#version 450
#extension GL_GOOGLE_include_directive : require
// Forward pass fragments. The colour target is sRGB, so the output here is linear.

layout(location = 0) in vec3 in_world_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_color;
layout(location = 4) in vec3 in_diffuse_light;   // VERTEX_LIGHTING only (ambient included)
layout(location = 5) in vec3 in_specular_light;

layout(push_constant) uniform Push {  // 128 bytes: the minimum every device guarantees
    mat4 view_projection;   // Vulkan clip space: y flip (and x flip) already applied
    vec4 camera_position;   // xyz
    vec4 base_color;
    vec4 emissive;          // rgb
    vec4 material;          // x metallic, y roughness, z unused, w alpha cutoff (ALPHA_MASK)
} pc;

#include "lighting.glsl"

// Material permutations, fixed per pipeline (the renderer builds one per combination in
// use): a CPU rasteriser such as lavapipe runs a branch it cannot rule out at compile
// time for every pixel, taken or not, so an untaken texture fetch costs what a taken one
// does. Constant ids 0, 3 and 4 are in lighting.glsl.
layout(constant_id = 1) const bool TEXTURED = false;
layout(constant_id = 2) const bool ALPHA_MASK = false;    // discard below the cutoff (pc.material.w)
layout(constant_id = 5) const bool DOUBLE_SIDED = false;  // light back faces too

layout(set = 1, binding = 0) uniform sampler2D base_texture;

layout(location = 0) out vec4 out_color;

void main() {
    vec4 albedo = pc.base_color * in_color;
    if (TEXTURED) albedo *= texture(base_texture, in_uv);
    if (ALPHA_MASK && albedo.a < pc.material.w) discard;
    float metallic = clamp(pc.material.x, 0.0, 1.0);
    vec3 specular_color = mix(vec3(0.04), albedo.rgb, metallic);
    vec3 color;
    if (VERTEX_LIGHTING) {
        color = albedo.rgb * in_diffuse_light + specular_color * in_specular_light + pc.emissive.rgb;
    } else {
        vec3 n = normalize(in_normal);
        if (DOUBLE_SIDED && !gl_FrontFacing) n = -n;
        LightSum sum = gather_lights(in_world_position, n, normalize(pc.camera_position.xyz - in_world_position), clamp(pc.material.y, 0.0, 1.0));
        color = albedo.rgb * sum.ambient + albedo.rgb * (1.0 - metallic) * sum.diffuse + specular_color * sum.specular + pc.emissive.rgb;
    }
    out_color = vec4(color, albedo.a);
}
