// The benchmark baseline's shadow pass (the original design's): every object, full detail,
// into a packed-depth map.
in vec3 in_position;
uniform mat4 u_light_view_proj;
uniform mat4 u_model;

void main() {
    gl_Position = u_light_view_proj * u_model * vec4(in_position, 1.0);
}
