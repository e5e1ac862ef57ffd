// Shows a texture on a screen rectangle: colour as is (u_channel < 0), or one channel as
// grey (the shadow-map debug view).
in vec2 v_uv;
uniform sampler2D u_image;
uniform int u_channel;
out vec4 f_color;

void main() {
    vec4 c = texture(u_image, v_uv);
    if (u_channel < 0) {
        f_color = vec4(c.rgb, 1.0);
    } else {
        f_color = vec4(vec3(clamp(c[u_channel], 0.0, 1.0)), 1.0);
    }
}
