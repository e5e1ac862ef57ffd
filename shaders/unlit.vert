// Gizmos and overlays: a solid colour with a little headlight shading so arrows read as 3D.
in vec3 in_position;
in vec3 in_normal;

uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec3 v_normal;

void main() {
    v_normal = mat3(u_model) * in_normal;
    gl_Position = u_view_proj * u_model * vec4(in_position, 1.0);
}
