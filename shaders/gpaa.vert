// Geometric post-process antialiasing (GPAA, E. Persson 2011): every edge the picture shows
// (edges.py) is drawn as a line over the finished frame. Each vertex carries its edge's two
// end points; v_line is the edge's line a*x + b*y + c = 0 in window pixels, the cross
// product of the end points in homogeneous window coordinates (exact even when an end lies
// behind the eye). The line is moved toward the eye by u_bias of its distance so it passes
// the depth test on the surface it lies on (the move is along the view ray: on screen the
// line stays put) and fails behind anything in front of it.
in vec3 in_position;
in vec3 in_other;
uniform mat4 u_view_proj;
uniform vec3 u_eye;
uniform vec4 u_viewport;  // x, y, w, h
uniform float u_bias;
flat out vec3 v_line;

vec3 window_h(vec4 c) {
    vec2 half_size = 0.5 * u_viewport.zw;
    return vec3(half_size * c.xy + (half_size + u_viewport.xy) * c.w, c.w);
}

void main() {
    v_line = cross(window_h(u_view_proj * vec4(in_position, 1.0)),
                   window_h(u_view_proj * vec4(in_other, 1.0)));
    gl_Position = u_view_proj * vec4(mix(in_position, u_eye, u_bias), 1.0);
}
