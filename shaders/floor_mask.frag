flat in int v_channel;
out vec4 f_mask;

void main() {
    vec4 m = vec4(1.0);
    m[v_channel] = 0.0;
    f_mask = m;
}
