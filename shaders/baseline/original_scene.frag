// The benchmark baseline's main pass, fragment stage: the original design's shadows with
// this renderer's lighting (lighting.glsl; scene.vert is the vertex stage, compiled with
// SHADOW_PATH_NONE since the light-space position is computed here, per fragment).
// Depth is packed into an RGBA8 colour map per light (original_depth.frag) and filtered by
// a hand-written bilinear PCF: 2x2 taps, each comparing 4 texels and blending them
// bilinearly (16 fetches a light). Prepended by programs.py as for scene.*, plus
// PACKED_SHADOWS (0/1).

#include "lighting.glsl"
#include "output.glsl"

#if NUM_LIGHTS > 0 && PACKED_SHADOWS
uniform sampler2D u_packed[NUM_LIGHTS];
uniform mat4 u_shadow_matrix[NUM_LIGHTS];
uniform float u_shadow_texel;
#endif

out vec4 f_color;

#if NUM_LIGHTS > 0 && PACKED_SHADOWS
float unpack_depth(vec4 c) {
    return dot(c, vec4(1.0, 1.0 / 255.0, 1.0 / 65025.0, 1.0 / 16581375.0));
}
float lit_texel(sampler2D map, ivec2 t, float ref) {
    return ref - 0.0015 <= unpack_depth(texelFetch(map, t, 0)) ? 1.0 : 0.0;
}
float bilinear_tap(sampler2D map, vec2 uv, float ref) {
    vec2 st = uv * vec2(textureSize(map, 0)) - 0.5;
    ivec2 i = ivec2(floor(st));
    vec2 f = fract(st);
    float a = lit_texel(map, i, ref), b = lit_texel(map, i + ivec2(1, 0), ref);
    float c = lit_texel(map, i + ivec2(0, 1), ref), d = lit_texel(map, i + ivec2(1, 1), ref);
    return mix(mix(a, b, f.x), mix(c, d, f.x), f.y);
}
float original_pcf(sampler2D map, mat4 m) {
    vec3 p = (m * vec4(v_world, 1.0)).xyz;
    if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;
    float h = 0.5 * u_shadow_texel;
    return 0.25 * (bilinear_tap(map, p.xy + vec2(-h, -h), p.z)
                 + bilinear_tap(map, p.xy + vec2( h, -h), p.z)
                 + bilinear_tap(map, p.xy + vec2(-h,  h), p.z)
                 + bilinear_tap(map, p.xy + vec2( h,  h), p.z));
}
#define VIS(i) original_pcf(u_packed[i], u_shadow_matrix[i])
#else
#define VIS(i) 1.0
#endif

void main() {
    vec3 albedo = u_color * albedo_at(v_uv);
    vec3 color = u_ambient * u_ka * albedo;
#if NUM_LIGHTS > 0
    vec3 n = surface_normal();
    vec3 v = normalize(u_eye - v_world);
    FOR_EACH_LIGHT(ADD_LIGHT)
#endif
    f_color = vec4(to_display(color), 1.0);
}
