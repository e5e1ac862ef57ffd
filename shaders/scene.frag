// Main pass, fragment stage. The lighting (shared with the benchmark baseline) is in
// lighting.glsl, its formula in scene.vert's header; this file reads the shadows, chosen by
// SHADOW_PATH (ShadowPath in modes.py):
// - DEPTH_MAPS: one sampler2DShadow per light (hardware depth compare, LINEAR = 2x2
//   bilinear PCF per tap), PCF_TAPS taps on a regular grid one texel apart, or spread along
//   the pixel's footprint where that is longer (shadow_pcf). When the context has too few
//   texture units, MAPS_PER_TEXTURE maps share a texture as tiles and each light's
//   look-ups are clamped to its tile's empty margin (limits.py).
// - FLOOR_MASKS: the floor reads floor-space shadow masks (LIGHTS_PER_MASK lights per RGBA
//   texture, see floor_mask.vert): a floor point's visibility is exactly whether casters
//   cover it projected along the light.
// - FLOOR_LIGHT: the floor's top face (ks = 0) reads its shadowed diffuse irradiance from
//   all lights at once from the floor light map (floor_light.vert), and loops over no light;
//   where the map comes prefiltered for an even side of taps (FLOOR_PREFILTERED) one tap
//   reads them all, else it takes the PCF_TAPS taps itself.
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
// Where a face is seen nearly edge-on (the boards' tops), one pixel covers a long strip of
// it, and taps one texel apart sample a point of that strip: a shadow narrower than the
// strip (a rod's) showed as rows of dark dots wherever the strip's centre fell on it. Where
// the pixel's footprint in the map is FOOTPRINT_ANISOTROPY times longer than wide (the
// tops: 10-20; the floor seen at 15-25 degrees: 2.5-4, which the grid already averages
// well enough) and longer than a texel, the taps are spread evenly along it instead (up to
// FOOTPRINT_TEXELS of it), so they average it. Other pixels keep exactly the grid of taps
// one texel apart.
#define FOOTPRINT_TEXELS 64.0
#define FOOTPRINT_ANISOTROPY 4.0
// `p` is where grid taps centre (clamped into a shared texture's tile), `q` the point
// itself (the footprint and spread taps: in a shared texture each of those is clamped to
// `bounds`, the tile less half a texel).
#if MAPS_PER_TEXTURE > 1
#define SPREAD_TAP(t) clamp(t, bounds.xy, bounds.zw)
#else
#define SPREAD_TAP(t) (t)
#endif
float shadow_pcf(sampler2DShadow map, vec3 p, vec2 q, vec4 bounds) {
    vec2 fx = dFdx(q) / u_shadow_texel;
    vec2 fy = dFdy(q) / u_shadow_texel;
    float a2 = dot(fx, fx), b2 = dot(fy, fy);
    vec2 major = a2 > b2 ? fx : fy;
    float len = sqrt(max(a2, b2));
    // From the grid where the strip is at most FOOTPRINT_ANISOTROPY times as long as wide
    // (or a texel long) to fully spread a texel beyond: nearly equal footprints (a tile's
    // coordinates against a whole texture's) then give nearly equal taps.
    float blend = clamp(len - max(FOOTPRINT_ANISOTROPY * sqrt(min(a2, b2)), 1.0), 0.0, 1.0);
    bool wide = blend > 0.0;
    vec2 step = major * (min(len, FOOTPRINT_TEXELS) / max(len, 1e-6) / float(PCF_TAPS))
        * u_shadow_texel;
    float sum = 0.0;
    for (int y = 0; y < PCF_K; ++y)
        for (int x = 0; x < PCF_K; ++x) {
            vec2 grid = p.xy + PCF_OFFSET(x, y) * u_shadow_texel;
            float k = float(y * PCF_K + x) - 0.5 * float(PCF_TAPS - 1);
            vec2 spread = SPREAD_TAP(mix(grid, q + k * step, blend));
            sum += texture(map, vec3(wide ? spread : grid, p.z));
        }
    return sum / float(PCF_K * PCF_K);
}
#if MAPS_PER_TEXTURE > 1
// A point outside its light's fitted extent reads the tile's lit margin, not a neighbour;
// spread taps stay inside the tile's fitted extent, less their bilinear half texel.
#define CLAMP(i) u_light_block.shadow_clamp[i]
#define TILE(i) (CLAMP(i) + vec4(-1.0, -1.0, 1.0, 1.0) * (PCF_REACH_TEXELS - 0.5) \
    * u_shadow_texel.xyxy)
#define VIS(i) shadow_pcf(u_shadow[(i) / MAPS_PER_TEXTURE], \
    vec3(clamp(v_ls[i].xy, CLAMP(i).xy, CLAMP(i).zw), v_ls[i].z), v_ls[i].xy, TILE(i))
#else
#define VIS(i) shadow_pcf(u_shadow[i], v_ls[i], v_ls[i].xy, vec4(0.0))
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
    vec3 albedo = u_color * albedo_at(v_uv);
    vec3 color = u_ambient * u_ka * albedo;
#if NUM_LIGHTS > 0
    vec3 n = surface_normal();
    vec3 v = normalize(u_eye - v_world);
#if SHADOW_PATH == SHADOW_PATH_FLOOR_LIGHT
    vec2 uv = min((v_world.xz - u_floor_rect.xy) * u_floor_rect.zw, u_floor_uv_max);
#if FLOOR_PREFILTERED
    // The map was prefiltered for these taps this frame (floor_light_filter.frag): one
    // tap half a texel back reads their mean.
    vec3 lit = texture(u_floor_light, uv - 0.5 * u_floor_texel).rgb;
#else
    vec3 lit = floor_pcf(u_floor_light, uv, u_floor_texel).rgb;
#endif
    color += u_kd * albedo * u_floor_unshadowed * lit;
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
