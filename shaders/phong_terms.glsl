// The original's Phong terms for one directional light (scene.vert's header has the model):
// x = max(N.L, 0), y = max(R.V, 0)^shininess where N.L > 0, else 0; R = reflect(-L, N).
// Shared by scene.vert (Gouraud: per vertex) and scene.frag (flat and Phong: per fragment).
vec2 phong_terms(vec3 n, vec3 l, vec3 v, float shininess) {
    float d = max(dot(n, l), 0.0);
    float s = d > 0.0 ? pow(max(dot(reflect(-l, n), v), 0.0), shininess) : 0.0;
    return vec2(d, s);
}
