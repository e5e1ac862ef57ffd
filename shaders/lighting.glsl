// The lighting both main-pass fragment shaders share: this renderer's scene.frag and the
// benchmark baseline's (baseline/original_scene.frag). Inputs from scene.vert, the material
// uniforms and the light block (lights.glsl), surface_normal(), and ADD_LIGHT(i): adds light
// i's term (scene.vert's header has the formula) weighted by VIS(i), its shadow visibility,
// which the including shader defines before main() expands ADD_LIGHT there with `albedo`,
// `color`, `n`, `v`.

centroid in vec3 v_world;
centroid in vec3 v_normal;
centroid in vec2 v_uv;

uniform sampler2D u_albedo;

// The albedo texture at `uv`, in linear light. ALBEDO_DISPLAY 1 (a CPU rasterizer): the
// texture holds the image's display values and a mip chain built in linear light
// (textures.py), and the filtered value is decoded here: llvmpipe filters 8-bit UNORM
// textures on its fast path, which sRGB ones miss (the floor's shading costs 13 % less).
// The decode's power segment is a degree-5 polynomial, least squares weighted by the
// encode's slope and exact at 1 (white stays 1): within 0.17 % of the IEC 61966-2-1
// curve, 0.02 of an 8-bit step once encoded again. Else the sampler decodes each texel
// before filtering (an sRGB texture).
vec3 albedo_at(vec2 uv) {
    vec3 c = texture(u_albedo, uv).rgb;
#if ALBEDO_DISPLAY
    vec3 hi = 0.000931209 + c * (0.032274618 + c * (0.523729108 + c * (0.652422933
        + c * (-0.287376704 + c * 0.078018835))));
    c = mix(hi, c / 12.92, lessThanEqual(c, vec3(0.04045)));
#endif
    return c;
}
uniform vec3 u_color;
uniform float u_ka;
uniform float u_kd;
uniform float u_ks;
uniform float u_shininess;
uniform float u_ambient;
uniform vec3 u_eye;

#if NUM_LIGHTS > 0
#include "lights.glsl"
#define TO_LIGHT(i) u_light_block.to_light[i].xyz
#define RADIANCE(i) u_light_block.radiance[i].rgb
#ifdef SHADING_GOURAUD
centroid in vec2 v_terms[NUM_LIGHTS];
#endif

// Flat: the face normal from screen-space derivatives; else the interpolated normal,
// turned toward the viewer on back faces (open meshes are drawn from both sides).
vec3 surface_normal() {
#ifdef SHADING_FLAT
    return normalize(cross(dFdx(v_world), dFdy(v_world)));
#else
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    return n;
#endif
}

#ifdef SHADING_GOURAUD
#define ADD_LIGHT(i) color += VIS(i) * RADIANCE(i) * (u_kd * v_terms[i].x * albedo + u_ks * v_terms[i].y);
#elif NO_SPECULAR
// ks = 0: the specular term is exactly zero, so it is not computed.
#define ADD_LIGHT(i) color += VIS(i) * RADIANCE(i) * (u_kd * max(dot(n, TO_LIGHT(i)), 0.0) * albedo);
#else
#include "phong_terms.glsl"
#define ADD_LIGHT(i) { \
    vec2 t_ = phong_terms(n, TO_LIGHT(i), v, u_shininess); \
    color += VIS(i) * RADIANCE(i) * (u_kd * t_.x * albedo + u_ks * t_.y); }
#endif
#endif
