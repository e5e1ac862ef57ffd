// Main pass, vertex stage. Prepended by programs.py: #version, NUM_LIGHTS, SHADING_FLAT |
// SHADING_GOURAUD | SHADING_PHONG, SHADOWS (0/1), FLOOR_MASK (0/1), ORIGINAL (0/1: the
// original design's shadows, for the benchmark), FLOOR_LIGHT (0/1: the floor's top face
// from the floor light map), NO_SPECULAR (0/1: ks = 0), PCF_TAPS,
// FOR_EACH_LIGHT(X) (expands X(0) X(1) ... one per light, so arrays are indexed by constants)
// and FOR_EACH_GROUP(X) (the same per group of four lights, for the floor masks).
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

#if NUM_LIGHTS > 0
uniform vec3 u_to_light[NUM_LIGHTS];
#if SHADOWS && !FLOOR_MASK && !FLOOR_LIGHT && !ORIGINAL
uniform mat4 u_shadow_matrix[NUM_LIGHTS];
uniform float u_normal_offset[NUM_LIGHTS];
out vec3 v_ls[NUM_LIGHTS];
#endif
#ifdef SHADING_GOURAUD
out vec2 v_terms[NUM_LIGHTS];
#endif
#endif

out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;

#define LIGHT_SPACE(i) { \
    float ndl_ = clamp(dot(n, u_to_light[i]), 0.0, 1.0); \
    vec3 p_ = world.xyz + n * (u_normal_offset[i] * (1.0 - ndl_)); \
    v_ls[i] = (u_shadow_matrix[i] * vec4(p_, 1.0)).xyz; }

#include "phong_terms.glsl"
#define GOURAUD_TERMS(i) v_terms[i] = phong_terms(n, u_to_light[i], v, u_shininess);

void main() {
    vec4 world = u_model * vec4(in_position, 1.0);
    vec3 n = normalize(u_normal_matrix * in_normal);
    v_world = world.xyz;
    v_normal = n;
    v_uv = in_uv;
#if NUM_LIGHTS > 0
#if SHADOWS && !FLOOR_MASK && !FLOOR_LIGHT && !ORIGINAL
    FOR_EACH_LIGHT(LIGHT_SPACE)
#endif
#ifdef SHADING_GOURAUD
    vec3 v = normalize(u_eye - world.xyz);
    FOR_EACH_LIGHT(GOURAUD_TERMS)
#endif
#endif
    gl_Position = u_view_proj * world;
}
