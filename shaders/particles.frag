#version 450
// A sprite: a soft round one (alpha falling off smoothly to the edge), or a frame of a
// flip-book (an atlas of premultiplied frames played row by row, fractional frames blending
// the two either side); a soft particle fades where the scene behind comes within its soft
// distance (docs/render.md).
layout(location = 0) in vec2 in_offset;
layout(location = 1) in vec4 in_color;
layout(location = 2) flat in vec4 in_sprite;
layout(set = 1, binding = 0) uniform sampler2D flipbook;
layout(set = 3, binding = 0) uniform sampler2D scene_depth;
layout(push_constant) uniform Push {
    mat4 view_projection;
    vec4 right;
    vec4 up;
    vec4 depth;  // x, y: the projection's [2][2] and [3][2]; z: 1 when the scene's depth may be read
} pc;
layout(location = 0) out vec4 out_color;

// The point `uv` (0..1, v up) of frame `f`, inset half a texel so a frame never samples its neighbour.
vec2 cell_uv(float f, vec2 uv) {
    float columns = in_sprite.y, rows = in_sprite.z;
    vec2 cell = vec2(mod(f, columns), floor(f / columns));
    vec2 texel = 0.5 * vec2(columns, rows) / vec2(textureSize(flipbook, 0));
    return (cell + clamp(vec2(uv.x, 1.0 - uv.y), texel, 1.0 - texel)) / vec2(columns, rows);
}

// The view distance of a depth-buffer value (Vulkan's 0..1 depth, a perspective projection).
float view_distance(float z) { return pc.depth.y / (z + pc.depth.x); }

void main() {
    vec4 c;
    if (in_sprite.x < 0.0) {
        float r = length(in_offset);
        if (r > 1.0) discard;
        c = vec4(in_color.rgb, in_color.a * (1.0 - smoothstep(0.3, 1.0, r)));
    } else {
        vec2 uv = in_offset * 0.5 + 0.5;
        float frames = in_sprite.y * in_sprite.z;
        float f = mod(in_sprite.x, frames);
        float f0 = floor(f);
        vec4 t = mix(texture(flipbook, cell_uv(f0, uv)), texture(flipbook, cell_uv(mod(f0 + 1.0, frames), uv)), f - f0);
        if (t.a < 1.0 / 255.0) discard;
        c = vec4(in_color.rgb * (t.rgb / t.a), in_color.a * t.a);
    }
    if (in_sprite.w > 0.0 && pc.depth.z > 0.0) {
        float behind = view_distance(texelFetch(scene_depth, ivec2(gl_FragCoord.xy), 0).r) - view_distance(gl_FragCoord.z);
        c.a *= clamp(behind / in_sprite.w, 0.0, 1.0);
    }
    out_color = c;
}
