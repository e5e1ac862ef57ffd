// Main pass, fragment stage. The lighting (shared with the benchmark baseline) is in
// lighting.glsl, its formula in scene.vert's header; this file reads the shadows, chosen by
// SHADOW_PATH (ShadowPath in modes.py):
// - DEPTH_MAPS: one sampler2DShadow per light (hardware depth compare, LINEAR = 2x2
//   bilinear PCF per tap), PCF_TAPS taps on a regular grid one texel apart. When the
//   context has too few texture units, MAPS_PER_TEXTURE maps share a texture as tiles
//   and each light's look-ups are clamped to its tile's empty margin (limits.py).
// - FLOOR_MASKS: the floor reads floor-space shadow masks (LIGHTS_PER_MASK lights per RGBA
//   texture, see floor_mask.vert): a floor point's visibility is exactly whether casters
//   cover it projected along the light.
// - FLOOR_LIGHT: the floor's top face (ks = 0) reads its shadowed diffuse irradiance from
//   all lights at once from the floor light map (floor_light.vert), and loops over no light.
// - NONE: no look-ups (every visibility is 1).

#include "lighting.glsl"
#include "output.glsl"

#if NUM_LIGHTS > 0
#if SHADOW_PATH == SHADOW_PATH_FLOOR_LIGHT
uniform sampler2D u_floor_light;  // shadowed irradiance / u_floor_unshadowed
uniform vec3 u_floor_unshadowed;
uniform vec4 u_floor_rect;
uniform vec2 u_floor_texel;
uniform vec2 u_floor_uv_max;
#elif SHADOW_PATH == SHADOW_PATH_FLOOR_MASKS
#define NUM_GROUPS ((NUM_LIGHTS + LIGHTS_PER_MASK - 1) / LIGHTS_PER_MASK)
uniform sampler2D u_mask[NUM_GROUPS];
uniform vec4 u_mask_rect[NUM_GROUPS];
uniform vec2 u_mask_texel;
#elif SHADOW_PATH == SHADOW_PATH_DEPTH_MAPS
centroid in vec3 v_ls[NUM_LIGHTS];
uniform sampler2DShadow u_shadow[SHADOW_TEXTURES];
uniform vec2 u_shadow_texel;
#if MAPS_PER_TEXTURE > 1
uniform vec4 u_shadow_clamp[NUM_LIGHTS];  // each light's tile, less the taps' reach
#endif
#endif
#endif

out vec4 f_color;

#if NUM_LIGHTS > 0 && SHADOW_PATH != SHADOW_PATH_NONE
// PCF_TAPS (1, 4, 9 or 16) taps on a K x K grid one texel apart, centred on the point.
#define PCF_K (PCF_TAPS == 1 ? 1 : PCF_TAPS == 4 ? 2 : PCF_TAPS == 9 ? 3 : 4)
#define PCF_OFFSET(x, y) (vec2(x, y) - 0.5 * float(PCF_K - 1))
#endif

#if NUM_LIGHTS > 0 && (SHADOW_PATH == SHADOW_PATH_FLOOR_MASKS || SHADOW_PATH == SHADOW_PATH_FLOOR_LIGHT)
// The same taps over a floor-space texture (masks: visibility; light map: irradiance).
vec4 floor_pcf(sampler2D map, vec2 uv, vec2 texel) {
    vec4 sum = vec4(0.0);
    for (int y = 0; y < PCF_K; ++y)
        for (int x = 0; x < PCF_K; ++x)
            sum += texture(map, uv + PCF_OFFSET(x, y) * texel);
    return sum / float(PCF_K * PCF_K);
}
#endif

// VIS(i): light i's visibility, as each path reads it.
#if NUM_LIGHTS > 0 && SHADOW_PATH == SHADOW_PATH_DEPTH_MAPS
float shadow_pcf(sampler2DShadow map, vec3 p) {
    float sum = 0.0;
    for (int y = 0; y < PCF_K; ++y)
        for (int x = 0; x < PCF_K; ++x)
            sum += texture(map, vec3(p.xy + PCF_OFFSET(x, y) * u_shadow_texel, p.z));
    return sum / float(PCF_K * PCF_K);
}
#if MAPS_PER_TEXTURE > 1
// A point outside its light's fitted extent reads the tile's lit margin, not a neighbour.
#define VIS(i) shadow_pcf(u_shadow[(i) / MAPS_PER_TEXTURE], \
    vec3(clamp(v_ls[i].xy, u_shadow_clamp[i].xy, u_shadow_clamp[i].zw), v_ls[i].z))
#else
#define VIS(i) shadow_pcf(u_shadow[i], v_ls[i])
#endif
#elif NUM_LIGHTS > 0 && SHADOW_PATH == SHADOW_PATH_FLOOR_MASKS
#define mask_pcf(mask, uv) floor_pcf(mask, uv, u_mask_texel)
#define MASK_GROUP(g) vis_g[g] = mask_pcf(u_mask[g], (v_world.xz - u_mask_rect[g].xy) * u_mask_rect[g].zw);
#define VIS(i) vis_g[(i) / LIGHTS_PER_MASK][(i) % LIGHTS_PER_MASK]
#else
// NONE; FLOOR_LIGHT shades from the light map without a per-light loop.
#define VIS(i) 1.0
#endif

void main() {
    vec3 albedo = u_color * texture(u_albedo, v_uv).rgb;
    vec3 color = u_ambient * u_ka * albedo;
#if NUM_LIGHTS > 0
    vec3 n = surface_normal();
    vec3 v = normalize(u_eye - v_world);
#if SHADOW_PATH == SHADOW_PATH_FLOOR_LIGHT
    vec2 uv = min((v_world.xz - u_floor_rect.xy) * u_floor_rect.zw, u_floor_uv_max);
    color += u_kd * albedo * u_floor_unshadowed * floor_pcf(u_floor_light, uv, u_floor_texel).rgb;
#else
#if SHADOW_PATH == SHADOW_PATH_FLOOR_MASKS
    vec4 vis_g[NUM_GROUPS];
    FOR_EACH_GROUP(MASK_GROUP)
#endif
    FOR_EACH_LIGHT(ADD_LIGHT)
#endif
#endif
    f_color = vec4(to_display(color), 1.0);
}
