// The backdrop (SkyMode.GRADIENT, sky.py): a grid of quads over the viewport at the far
// plane (depth 1), drawn after the scene with a LEQUAL depth test so only pixels nothing
// else covers are shaded. The sky's colours change slowly across the picture, so they are
// computed here per grid vertex (display values) and interpolated: the sky colour (the
// horizon colour up to the zenith colour by elevation, plus a glow around the direction
// toward the first light) and the haze the ground fades into (the sky's colour at the
// horizon in this direction). v_far is the far-plane point in homogeneous world
// coordinates (linear in screen space: interpolated and divided per fragment it gives the
// exact view ray). Sky colours are display colours as the scene file gives them: with no
// glow the horizon and zenith show exactly as set, whatever the exposure.

#include "output.glsl"

in vec2 in_ndc;
uniform mat4 u_inv_view_proj;
uniform vec3 u_eye;
uniform vec3 u_zenith;    // linear
uniform vec3 u_horizon;   // linear
uniform vec3 u_glow_dir;  // toward the first light (unit); zero for none
uniform vec3 u_glow;      // the glow's linear colour at its centre
out vec4 v_far;
out vec3 v_sky;
out vec3 v_haze;

vec3 sky(float up, float toward_light) {
    float t = 1.0 - pow(1.0 - clamp(up, 0.0, 1.0), 3.0);
    vec3 c = mix(u_horizon, u_zenith, t) + u_glow * pow(max(toward_light, 0.0), 6.0);
    return srgb_encode(clamp(c, 0.0, 1.0));
}

void main() {
    v_far = u_inv_view_proj * vec4(in_ndc, 1.0, 1.0);
    vec3 d = normalize(v_far.xyz / v_far.w - u_eye);
    v_sky = sky(d.y, dot(d, u_glow_dir));
    vec2 level = d.xz * inversesqrt(max(dot(d.xz, d.xz), 1e-12));
    v_haze = sky(0.0, dot(level, u_glow_dir.xz));
    gl_Position = vec4(in_ndc, 1.0, 1.0);
}
