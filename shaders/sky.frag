// The backdrop's fragments (see sky.vert): the interpolated sky colour above the horizon;
// below it the ground plane y = u_ground_y under the floor, carrying on the floor's texture
// from the floor's own UVs, faded into the haze with distance. The ground is a backdrop:
// its texture (display values) is tinted by u_ground_tint, the tone-mapped shade of the
// light falling on it (sky.py), rather than lit and tone-mapped per pixel. This pass shades
// every empty pixel, often most of the frame, so it is kept to one texture fetch, one
// exp2 and no sRGB encode.

in vec4 v_far;
in vec3 v_sky;
in vec3 v_haze;
uniform vec3 u_eye;
uniform float u_ground_y;
uniform vec3 u_ground_tint;  // display-value multiplier of the texture
uniform vec4 u_ground_uv;    // u = x * .x + .y, v = z * .z + .w
uniform float u_fog;         // log2(e) / fog distance (m)
uniform sampler2D u_albedo;  // the floor's texture, display values (not decoded)
out vec4 f_color;

void main() {
    vec3 r = v_far.xyz / v_far.w - u_eye;
    bool ground = r.y < 0.0 && u_eye.y > u_ground_y;
    // Sky pixels look up a far ground point so every pixel samples (derivatives stay defined).
    float t = ground ? (u_ground_y - u_eye.y) / r.y : 1e3;
    vec3 p = u_eye + r * t;
    vec2 uv = vec2(p.x * u_ground_uv.x + u_ground_uv.y, p.z * u_ground_uv.z + u_ground_uv.w);
    vec3 lit = texture(u_albedo, uv).rgb * u_ground_tint;
    vec3 below = mix(v_haze, lit, exp2(-t * length(r) * u_fog));
    f_color = vec4(ground ? below : v_sky, 1.0);
}
