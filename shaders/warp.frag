#version 450
// A screen's viewport through its projector correction, as engine/warp's correct_image does
// on the CPU: this output pixel's centre through the warp (a grid, bilinear) to a place in
// the drawn image, that image sampled bilinearly in linear light (an sRGB image: texels come
// back linear), times the blend weight, with the black level raised. Texel by texel
// (texelFetch) rather than with a sampler's filtering, so NaN holes and exact texel centres
// behave as on the CPU.
layout(set = 0, binding = 0) uniform sampler2D drawn;  // the rig's views of the whole output
layout(std430, set = 0, binding = 1) readonly buffer Maps { float values[]; } maps;  // every screen's grids

layout(push_constant) uniform Push {
    ivec4 target;  // this screen's viewport in the target: x, y, width, height
    ivec4 source;  // and in the drawn image
    ivec4 warp;  // offset into maps (floats), columns, rows, flags (1: present, 2: texel centres)
    ivec4 blend;  // the same for the blend weights
    ivec4 black;  // and the black level
} pc;

layout(location = 0) out vec4 out_color;

// The grid coordinate of s (0..1) with n points, edge to edge or at texel centres.
float grid_place(float s, int n, bool centres) {
    const float g = centres ? s * float(n) - 0.5 : s * float(n - 1);
    return clamp(g, 0.0, float(n - 1));
}

float map_at(ivec4 m, vec2 st) {
    const bool centres = (m.w & 2) != 0;
    const float gx = grid_place(st.x, m.y, centres), gy = grid_place(st.y, m.z, centres);
    const int x0 = int(gx), y0 = int(gy), x1 = min(x0 + 1, m.y - 1), y1 = min(y0 + 1, m.z - 1);
    const float fx = gx - float(x0), fy = gy - float(y0);
    const float a = maps.values[m.x + y0 * m.y + x0], b = maps.values[m.x + y0 * m.y + x1];
    const float c = maps.values[m.x + y1 * m.y + x0], d = maps.values[m.x + y1 * m.y + x1];
    const float top = a * (1.0 - fx) + b * fx, bottom = c * (1.0 - fx) + d * fx;
    return top * (1.0 - fy) + bottom * fy;
}

vec2 warp_at(vec2 st) {
    const bool centres = (pc.warp.w & 2) != 0;
    const float gx = grid_place(st.x, pc.warp.y, centres), gy = grid_place(st.y, pc.warp.z, centres);
    const int x0 = int(gx), y0 = int(gy), x1 = min(x0 + 1, pc.warp.y - 1), y1 = min(y0 + 1, pc.warp.z - 1);
    const float fx = gx - float(x0), fy = gy - float(y0);
    const int row0 = pc.warp.x + 2 * y0 * pc.warp.y, row1 = pc.warp.x + 2 * y1 * pc.warp.y;
    const vec2 a = vec2(maps.values[row0 + 2 * x0], maps.values[row0 + 2 * x0 + 1]);
    const vec2 b = vec2(maps.values[row0 + 2 * x1], maps.values[row0 + 2 * x1 + 1]);
    const vec2 c = vec2(maps.values[row1 + 2 * x0], maps.values[row1 + 2 * x0 + 1]);
    const vec2 d = vec2(maps.values[row1 + 2 * x1], maps.values[row1 + 2 * x1 + 1]);
    // A corner with nothing (NaN) leaves nothing, unless exactly on the other one (as on the CPU).
    const vec2 top = fx == 0.0 ? a : a * (1.0 - fx) + b * fx;
    const vec2 bottom = fx == 0.0 ? c : c * (1.0 - fx) + d * fx;
    return fy == 0.0 ? top : top * (1.0 - fy) + bottom * fy;
}

vec3 texel(int x, int y) {
    const int cx = clamp(x, pc.source.x, pc.source.x + pc.source.z - 1), cy = clamp(y, pc.source.y, pc.source.y + pc.source.w - 1);
    return texelFetch(drawn, ivec2(cx, cy), 0).rgb;
}

void main() {
    const vec2 st = (gl_FragCoord.xy - vec2(pc.target.xy)) / vec2(pc.target.zw);
    const vec2 uv = (pc.warp.w & 1) != 0 ? warp_at(st) : st;
    if (any(isnan(uv)) || any(isinf(uv)) || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) {
        out_color = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    const float weight = (pc.blend.w & 1) != 0 ? clamp(map_at(pc.blend, st), 0.0, 1.0) : 1.0;
    const float black = (pc.black.w & 1) != 0 ? clamp(map_at(pc.black, st), 0.0, 1.0) : 0.0;
    // In the drawn image's pixels, centres at +0.5.
    const vec2 p = vec2(pc.source.xy) + uv * vec2(pc.source.zw) - 0.5;
    const vec2 p0 = floor(p);
    const vec2 f = p - p0;
    const int x0 = int(p0.x), y0 = int(p0.y);
    vec3 colour;
    if (weight == 1.0 && black == 0.0 && abs(f.x) < 1e-4 && abs(f.y) < 1e-4) {
        colour = texel(x0, y0);  // on a texel centre: that texel, exactly
    } else {
        const vec3 top = texel(x0, y0) * (1.0 - f.x) + texel(x0 + 1, y0) * f.x;
        const vec3 bottom = texel(x0, y0 + 1) * (1.0 - f.x) + texel(x0 + 1, y0 + 1) * f.x;
        colour = (top * (1.0 - f.y) + bottom * f.y) * weight * (1.0 - black) + black;
    }
    out_color = vec4(colour, 1.0);
}
