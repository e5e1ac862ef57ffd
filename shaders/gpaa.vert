// Geometric post-process antialiasing (GPAA, after E. Persson 2011): every edge the picture
// shows (edges.py) is drawn as a line over the finished frame, three times (instances): on
// the pixels it crosses and one pixel to either side across it, the pixels a slanted edge
// can cover part of. Each vertex carries its edge's two end points; v_line is the edge's
// line a*x + b*y + c = 0 in window pixels, the cross product of the end points in
// homogeneous window coordinates (exact even when an end lies behind the eye). The line is
// moved toward the eye by u_bias of its distance so it passes the depth test on the
// surface it lies on (the move is along the view ray: on screen the line stays put) and
// fails behind anything in front of it.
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
    vec4 a = u_view_proj * vec4(in_position, 1.0);
    vec4 b = u_view_proj * vec4(in_other, 1.0);
    v_line = cross(window_h(a), window_h(b));
    vec4 p = u_view_proj * vec4(mix(in_position, u_eye, u_bias), 1.0);
    // Instances 0, 1, 2: one pixel to one side, on the line, one pixel to the other side,
    // across the line's minor axis (y for a mostly horizontal edge).
    vec2 d = (b.xy / b.w - a.xy / a.w) * u_viewport.zw;
    vec2 across = abs(d.x) >= abs(d.y) ? vec2(0.0, 2.0 / u_viewport.w) : vec2(2.0 / u_viewport.z, 0.0);
    p.xy += across * float(gl_InstanceID - 1) * p.w;
    gl_Position = p;
}
