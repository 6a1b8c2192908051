#version 450
// Blinn-Phong lighting with PBR-style material inputs (base colour, metallic,
// roughness), a few directional and point lights, hemisphere ambient. The colour target
// is sRGB, so the output here is linear.

layout(location = 0) in vec3 in_world_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 3) in vec4 in_color;

layout(push_constant) uniform Push {  // 128 bytes: the minimum every device guarantees
    mat4 view_projection;   // Vulkan clip space: y flip (and x flip) already applied
    vec4 camera_position;   // xyz
    vec4 base_color;
    vec4 emissive;          // rgb
    vec4 material;          // x metallic, y roughness, z unlit (> 0.5), w alpha cutoff (0: none)
} pc;

const int MAX_DIRECTIONAL = 4;
const int MAX_POINT = 8;

layout(set = 0, binding = 0) uniform Lights {
    vec4 sky_ambient;        // rgb
    vec4 ground_ambient;
    ivec4 counts;            // x: directional, y: point
    vec4 directional_direction[MAX_DIRECTIONAL];  // towards the light
    vec4 directional_color[MAX_DIRECTIONAL];      // rgb * intensity
    vec4 point_position[MAX_POINT];               // xyz, w: range (0 = unlimited)
    vec4 point_color[MAX_POINT];
} lights;

layout(set = 1, binding = 0) uniform sampler2D base_texture;

layout(location = 0) out vec4 out_color;

vec3 shade(vec3 albedo, vec3 n, vec3 v, vec3 l, vec3 radiance, float metallic, float roughness) {
    float diffuse = max(dot(n, l), 0.0);
    vec3 h = normalize(l + v);
    float shininess = mix(256.0, 4.0, roughness);
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), shininess) * (1.0 - 0.7 * roughness) : 0.0;
    vec3 specular_color = mix(vec3(0.04), albedo, metallic);
    return radiance * (albedo * (1.0 - metallic) * diffuse + specular_color * specular);
}

void main() {
    vec4 albedo = pc.base_color * texture(base_texture, in_uv) * in_color;
    if (pc.material.w > 0.0 && albedo.a < pc.material.w) discard;
    if (pc.material.z > 0.5) {
        out_color = albedo;
        return;
    }
    float metallic = clamp(pc.material.x, 0.0, 1.0);
    float roughness = clamp(pc.material.y, 0.0, 1.0);
    vec3 n = normalize(in_normal);
    if (!gl_FrontFacing) n = -n;  // double-sided materials light their back faces
    vec3 v = normalize(pc.camera_position.xyz - in_world_position);

    vec3 ambient = mix(lights.ground_ambient.rgb, lights.sky_ambient.rgb, n.y * 0.5 + 0.5);
    vec3 color = albedo.rgb * ambient + pc.emissive.rgb;
    for (int i = 0; i < lights.counts.x && i < MAX_DIRECTIONAL; ++i) {
        color += shade(albedo.rgb, n, v, normalize(lights.directional_direction[i].xyz), lights.directional_color[i].rgb, metallic, roughness);
    }
    for (int i = 0; i < lights.counts.y && i < MAX_POINT; ++i) {
        vec3 to_light = lights.point_position[i].xyz - in_world_position;
        float d = length(to_light);
        float range = lights.point_position[i].w;
        float falloff = 1.0 / max(d * d, 1e-4);
        if (range > 0.0) {
            float x = clamp(1.0 - pow(d / range, 4.0), 0.0, 1.0);
            falloff *= x * x;
        }
        color += shade(albedo.rgb, n, v, to_light / max(d, 1e-4), lights.point_color[i].rgb * falloff, metallic, roughness);
    }
    out_color = vec4(color, albedo.a);
}
