flat in vec3 v_term;
out vec4 f_light;

void main() {
    f_light = vec4(v_term, 0.0);
}
