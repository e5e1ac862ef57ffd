// Floor light map: caster triangles (world space) projected along each light's travel
// direction d onto the floor plane y = u_floor_y (as in floor_mask.vert) and rasterized in
// floor coordinates (x, z). One instance per light; the fragment subtracts that light's
// share of the unshadowed floor irradiance (REVERSE_SUBTRACT blending) from the cleared 1.
// Instance i is drawn at a depth that falls with i and the depth test is LESS, so a texel
// covered by several of one light's triangles loses that light's term once, while later
// lights (nearer depths) still pass. Prepended by programs.py: #version, MAX_LIGHTS,
// MIN_DOWNWARD.
in vec3 in_position;

uniform vec3 u_dirs[MAX_LIGHTS];
// radiance * max(N.L, 0) per light / the sum over lights (N the floor's up normal): the
// map holds 1 where all light arrives
uniform vec3 u_terms[MAX_LIGHTS];
uniform int u_lights;
uniform float u_floor_y;
uniform vec4 u_rect;  // x0, z0, 1/width, 1/depth of the floor area the viewport covers

flat out vec3 v_term;

void main() {
    int i = gl_InstanceID;
    vec3 d = u_dirs[i];
    float t = (in_position.y - u_floor_y) / max(-d.y, 1e-4);
    vec3 q = in_position + d * t;
    vec2 uv = (q.xz - u_rect.xy) * u_rect.zw;
    v_term = u_terms[i];
    // Points below the floor project backwards, and lights that travel upward or nearly
    // horizontally (-d.y < MIN_DOWNWARD) light the floor too little to matter: clip them.
    bool drop = t < 0.0 || -d.y < MIN_DOWNWARD;
    float depth = 1.0 - 2.0 * float(i + 1) / float(u_lights + 1);
    gl_Position = vec4(uv * 2.0 - 1.0, drop ? 2.0 : depth, 1.0);
}
