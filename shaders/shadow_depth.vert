// Shadow pass: caster triangles (already in world space) into one light's depth map.
in vec3 in_position;
uniform mat4 u_light_view_proj;

void main() {
    gl_Position = u_light_view_proj * vec4(in_position, 1.0);
}
