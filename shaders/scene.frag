// Main pass, fragment stage. The lighting formula is written out in scene.vert's header.
// Shadows: one sampler2DShadow per light (hardware depth compare, LINEAR = 2x2 bilinear PCF
// per tap), PCF_TAPS taps on a regular grid one texel apart. With FLOOR_MASK the floor
// instead reads floor-space shadow masks (4 lights per RGBA texture, see floor_mask.vert):
// a floor point's visibility is exactly whether casters cover it projected along the light.
// With FLOOR_LIGHT the floor's top face (ks = 0) reads its shadowed diffuse irradiance from
// all lights at once from the floor light map (floor_light.vert), and loops over no light.

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;

uniform sampler2D u_albedo;
uniform vec3 u_color;
uniform float u_ka;
uniform float u_kd;
uniform float u_ks;
uniform float u_shininess;
uniform float u_ambient;
uniform vec3 u_eye;

#if NUM_LIGHTS > 0
uniform vec3 u_to_light[NUM_LIGHTS];
uniform vec3 u_radiance[NUM_LIGHTS];
#ifdef SHADING_GOURAUD
in vec2 v_terms[NUM_LIGHTS];
#endif
#if SHADOWS && FLOOR_LIGHT
uniform sampler2D u_floor_light;  // shadowed irradiance / u_floor_unshadowed
uniform vec3 u_floor_unshadowed;
uniform vec4 u_floor_rect;
uniform vec2 u_floor_texel;
uniform vec2 u_floor_uv_max;
#elif SHADOWS && FLOOR_MASK
#define NUM_GROUPS ((NUM_LIGHTS + 3) / 4)
uniform sampler2D u_mask[NUM_GROUPS];
uniform vec4 u_mask_rect[NUM_GROUPS];
uniform vec2 u_mask_texel;
#elif SHADOWS && ORIGINAL
uniform sampler2D u_packed[NUM_LIGHTS];
uniform mat4 u_shadow_matrix[NUM_LIGHTS];
uniform float u_shadow_texel;
#elif SHADOWS
in vec3 v_ls[NUM_LIGHTS];
uniform sampler2DShadow u_shadow[NUM_LIGHTS];
uniform float u_shadow_texel;
#endif
#endif

out vec4 f_color;

#if NUM_LIGHTS > 0 && SHADOWS && !ORIGINAL
// PCF_TAPS (1, 4, 9 or 16) taps on a K x K grid one texel apart, centred on the point.
#define PCF_K (PCF_TAPS == 1 ? 1 : PCF_TAPS == 4 ? 2 : PCF_TAPS == 9 ? 3 : 4)
#define PCF_OFFSET(x, y) (vec2(x, y) - 0.5 * float(PCF_K - 1))
#endif

#if NUM_LIGHTS > 0 && SHADOWS && !FLOOR_MASK && !FLOOR_LIGHT && !ORIGINAL
float shadow_pcf(sampler2DShadow map, vec3 p) {
    float sum = 0.0;
    for (int y = 0; y < PCF_K; ++y)
        for (int x = 0; x < PCF_K; ++x)
            sum += texture(map, vec3(p.xy + PCF_OFFSET(x, y) * u_shadow_texel, p.z));
    return sum / float(PCF_K * PCF_K);
}
#endif

#if NUM_LIGHTS > 0 && SHADOWS && (FLOOR_MASK || FLOOR_LIGHT)
// The same taps over a floor-space texture (masks: visibility; light map: irradiance).
vec4 floor_pcf(sampler2D map, vec2 uv, vec2 texel) {
    vec4 sum = vec4(0.0);
    for (int y = 0; y < PCF_K; ++y)
        for (int x = 0; x < PCF_K; ++x)
            sum += texture(map, uv + PCF_OFFSET(x, y) * texel);
    return sum / float(PCF_K * PCF_K);
}
#endif

#if NUM_LIGHTS > 0 && SHADOWS && FLOOR_MASK
#define mask_pcf(mask, uv) floor_pcf(mask, uv, u_mask_texel)
#define MASK_GROUP(g) vis_g[g] = mask_pcf(u_mask[g], (v_world.xz - u_mask_rect[g].xy) * u_mask_rect[g].zw);
#endif

#if NUM_LIGHTS > 0 && SHADOWS && ORIGINAL
// The original design's method: depth packed into an RGBA8 colour map per light and a
// hand-written bilinear PCF: 2x2 taps, each comparing 4 texels and blending them
// bilinearly (16 fetches a light), light-space position computed per fragment.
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
#elif NUM_LIGHTS > 0 && SHADOWS && FLOOR_MASK
#define VIS(i) vis_g[(i) / 4][(i) % 4]
#elif NUM_LIGHTS > 0 && SHADOWS
#define VIS(i) shadow_pcf(u_shadow[i], v_ls[i])
#else
#define VIS(i) 1.0
#endif

#ifdef SHADING_GOURAUD
#define ADD_LIGHT(i) color += VIS(i) * u_radiance[i] * (u_kd * v_terms[i].x * albedo + u_ks * v_terms[i].y);
#elif NO_SPECULAR
// ks = 0: the specular term is exactly zero, so it is not computed.
#define ADD_LIGHT(i) color += VIS(i) * u_radiance[i] * (u_kd * max(dot(n, u_to_light[i]), 0.0) * albedo);
#else
#include "phong_terms.glsl"
#define ADD_LIGHT(i) { \
    vec2 t_ = phong_terms(n, u_to_light[i], v, u_shininess); \
    color += VIS(i) * u_radiance[i] * (u_kd * t_.x * albedo + u_ks * t_.y); }
#endif

void main() {
    vec3 albedo = u_color * texture(u_albedo, v_uv).rgb;
    vec3 color = u_ambient * u_ka * albedo;
#if NUM_LIGHTS > 0
#ifdef SHADING_FLAT
    vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
#else
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
#endif
    vec3 v = normalize(u_eye - v_world);
#if SHADOWS && FLOOR_LIGHT
    vec2 uv = min((v_world.xz - u_floor_rect.xy) * u_floor_rect.zw, u_floor_uv_max);
    color += u_kd * albedo * u_floor_unshadowed * floor_pcf(u_floor_light, uv, u_floor_texel).rgb;
#else
#if SHADOWS && FLOOR_MASK
    vec4 vis_g[NUM_GROUPS];
    FOR_EACH_GROUP(MASK_GROUP)
#endif
    FOR_EACH_LIGHT(ADD_LIGHT)
#endif
#endif
    f_color = vec4(color, 1.0);
}
