// A screen-space quad: in_position in 0..1 of the rectangle u_rect (x, y, w, h in NDC),
// showing the part u_uv_rect (u, v, w, h) of the texture.
in vec2 in_position;
uniform vec4 u_rect;
uniform vec4 u_uv_rect;
out vec2 v_uv;

void main() {
    v_uv = u_uv_rect.xy + in_position * u_uv_rect.zw;
    gl_Position = vec4(u_rect.xy + in_position * u_rect.zw, 0.0, 1.0);
}
