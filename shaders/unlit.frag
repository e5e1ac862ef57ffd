in vec3 v_normal;
uniform vec3 u_color;
uniform vec3 u_view_dir;   // toward the eye; zero for pure colour (lines)
out vec4 f_color;

void main() {
    float k = dot(u_view_dir, u_view_dir) > 0.0
        ? 0.55 + 0.45 * abs(dot(normalize(v_normal), u_view_dir)) : 1.0;
    f_color = vec4(u_color * k, 1.0);
}
