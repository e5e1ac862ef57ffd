// The backdrop: one triangle covering the viewport at the far plane (depth 1), drawn after
// the scene with a LEQUAL depth test so only pixels nothing else covers are shaded.
// v_far is the pixel's far-plane point in homogeneous world coordinates (linear in screen
// space, so interpolating it and dividing per fragment gives the exact view ray).
uniform mat4 u_inv_view_proj;
out vec4 v_far;

void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    v_far = u_inv_view_proj * vec4(p, 1.0, 1.0);
    gl_Position = vec4(p, 1.0, 1.0);
}
