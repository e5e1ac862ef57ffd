// Main pass, vertex stage (also the benchmark baseline's, shaders/baseline/). Prepended by
// programs.py: #version, the shared constants (MAX_LIGHTS, LIGHTS_PER_MASK, SHADOW_PATH_*),
// NUM_LIGHTS, SHADING_FLAT | SHADING_GOURAUD | SHADING_PHONG, SHADOW_PATH (one of
// SHADOW_PATH_NONE, _DEPTH_MAPS, _FLOOR_MASKS, _FLOOR_LIGHT: ShadowPath in modes.py),
// NO_SPECULAR (0/1: ks = 0), PCF_TAPS, MAPS_PER_TEXTURE and SHADOW_TEXTURES (depth maps
// sharing a texture as tiles, and the textures), FOR_EACH_LIGHT(X) (expands X(0) X(1) ...
// one per light, so arrays are indexed by constants) and FOR_EACH_GROUP(X) (the same per
// group of LIGHTS_PER_MASK lights, for the floor masks).
//
// Lighting model (the original's Phong model, directional lights, no distance term):
//   I = ambient*ka*albedo
//     + sum_l vis_l * power_l*color_l * (kd*max(N.L_l, 0)*albedo + ks*spec_l)
//   spec_l = max(R_l.V, 0)^shininess when N.L_l > 0, else 0;  R_l = reflect(-L_l, N)
//   albedo = material colour * texture (a 1x1 white texture when untextured)
// L_l points toward the light (minus the light's travel direction), V toward the eye;
// vis_l in [0, 1] is the PCF-filtered shadow visibility. The result is clamped by the RGBA8
// target. Gouraud evaluates max(N.L,0) and spec_l per vertex and interpolates them;
// flat uses the face normal; Phong the interpolated normal per fragment.

in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;

uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_proj;
uniform vec3 u_eye;
uniform float u_shininess;
uniform vec2 u_uv_scale;  // the floor: texture repeats a metre whatever its size; else 1, 1

#if NUM_LIGHTS > 0
#include "lights.glsl"
#if SHADOW_PATH == SHADOW_PATH_DEPTH_MAPS
centroid out vec3 v_ls[NUM_LIGHTS];
#endif
#ifdef SHADING_GOURAUD
centroid out vec2 v_terms[NUM_LIGHTS];
#endif
#endif

centroid out vec3 v_world;
centroid out vec3 v_normal;
centroid out vec2 v_uv;

#define LIGHT_SPACE(i) { \
    float ndl_ = clamp(dot(n, u_light_block.to_light[i].xyz), 0.0, 1.0); \
    vec3 p_ = world.xyz + n * (u_light_block.to_light[i].w * (1.0 - ndl_)); \
    v_ls[i] = (u_light_block.shadow_matrix[i] * vec4(p_, 1.0)).xyz; }

#include "phong_terms.glsl"
#define GOURAUD_TERMS(i) v_terms[i] = phong_terms(n, u_light_block.to_light[i].xyz, v, u_shininess);

void main() {
    vec4 world = u_model * vec4(in_position, 1.0);
    vec3 n = normalize(u_normal_matrix * in_normal);
    v_world = world.xyz;
    v_normal = n;
    v_uv = in_uv * u_uv_scale;
#if NUM_LIGHTS > 0
#if SHADOW_PATH == SHADOW_PATH_DEPTH_MAPS
    FOR_EACH_LIGHT(LIGHT_SPACE)
#endif
#ifdef SHADING_GOURAUD
    vec3 v = normalize(u_eye - world.xyz);
    FOR_EACH_LIGHT(GOURAUD_TERMS)
#endif
#endif
    gl_Position = u_view_proj * world;
}
