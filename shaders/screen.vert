// A screen-space quad: in_position in 0..1 of the rectangle u_rect (x, y, w, h in NDC).
in vec2 in_position;
uniform vec4 u_rect;
out vec2 v_uv;

void main() {
    v_uv = in_position;
    gl_Position = vec4(u_rect.xy + in_position * u_rect.zw, 0.0, 1.0);
}
