// Shows a texture on a screen rectangle: colour as is (upscale blit), or one channel as
// grey with a contrast stretch (shadow-map debug view: u_channel >= 0).
in vec2 v_uv;
uniform sampler2D u_image;
uniform int u_channel;
uniform vec2 u_range;  // values mapped to black..white in the debug view
out vec4 f_color;

void main() {
    vec4 c = texture(u_image, v_uv);
    if (u_channel < 0) {
        f_color = vec4(c.rgb, 1.0);
    } else {
        float x = clamp((c[u_channel] - u_range.x) / max(u_range.y - u_range.x, 1e-6), 0.0, 1.0);
        f_color = vec4(vec3(x), 1.0);
    }
}
