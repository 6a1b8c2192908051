#version 450
// The screen layer (a HUD, a menu): pixel positions from the image's top-left corner, an
// sRGB vertex colour (Dear ImGui's), a texture coordinate.
layout(location = 0) in vec2 in_position;
layout(location = 1) in vec2 in_uv;
layout(location = 2) in vec4 in_color;  // R8G8B8A8_UNORM: sRGB-encoded values
layout(push_constant) uniform Push {
    vec4 scale_translate;  // pixels to clip space: xy scale, zw translate
} pc;
layout(location = 0) out vec2 out_uv;
layout(location = 1) out vec4 out_color;

// The attachments are sRGB: the colour is blended in linear light, so it is decoded here.
vec3 srgb_to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    out_uv = in_uv;
    out_color = vec4(srgb_to_linear(in_color.rgb), in_color.a);
    gl_Position = vec4(in_position * pc.scale_translate.xy + pc.scale_translate.zw, 0.0, 1.0);
}
