// The gradient sky and the ground plane (SkyMode.GRADIENT, sky.py).
// Sky: linear-light blend from the horizon colour up to the zenith (background) colour by
// elevation, plus a glow around the direction toward the first light. Sky colours are
// display colours (sRGB as the scene file gives them): with no glow the horizon and zenith
// show exactly as set, whatever the exposure.
// Ground: the plane y = u_ground_y below the floor, lit like a matte floor without shadows
// (u_ground_light = ambient*ka + kd*sum of the lights' power*colour*N.L, linear), its albedo
// the ground colour times the floor's texture continued from the floor's own UVs; it goes
// through the display transform like the scene, then fades into the horizon's colour.

#include "output.glsl"

in vec4 v_far;
uniform vec3 u_eye;
uniform vec3 u_zenith;        // linear
uniform vec3 u_horizon;       // linear
uniform vec3 u_glow_dir;      // toward the first light (unit); zero for none
uniform vec3 u_glow;          // the glow's linear colour at its centre
uniform float u_ground_y;
uniform vec3 u_ground_albedo; // linear ground colour
uniform vec3 u_ground_light;
uniform vec4 u_ground_uv;     // u = x * .x + .y, v = z * .z + .w
uniform float u_fog;          // 1 / fog distance (m)
uniform sampler2D u_albedo;
out vec4 f_color;

vec3 sky(vec3 d) {
    float up = clamp(d.y, 0.0, 1.0);
    vec3 c = mix(u_horizon, u_zenith, sqrt(up));
    float g = max(dot(d, u_glow_dir), 0.0);
    return c + u_glow * (0.25 * pow(g, 6.0) + 0.75 * pow(g, 300.0));
}

void main() {
    vec3 d = normalize(v_far.xyz / v_far.w - u_eye);
    vec3 sky_display = srgb_encode(clamp(sky(d), 0.0, 1.0));
    bool ground = d.y < -1e-5 && u_eye.y > u_ground_y;
    // Sky pixels look up a far ground point so every pixel samples (derivatives stay defined).
    float t = ground ? (u_ground_y - u_eye.y) / d.y : 1e4;
    vec3 p = u_eye + d * t;
    vec3 texel = texture(u_albedo, vec2(p.x * u_ground_uv.x + u_ground_uv.y,
                                        p.z * u_ground_uv.z + u_ground_uv.w)).rgb;
    vec3 lit = to_display(u_ground_albedo * texel * u_ground_light);
    vec3 haze = srgb_encode(clamp(sky(normalize(vec3(d.x, 0.0, d.z) + vec3(0.0, 1e-6, 0.0))), 0.0, 1.0));
    vec3 ground_display = mix(lit, haze, 1.0 - exp(-t * u_fog));
    f_color = vec4(ground ? ground_display : sky_display, 1.0);
}
