// Floor shadow masks: caster triangles (world space) projected along each light's travel
// direction d onto the floor plane y = u_floor_y, q = p + d * (p.y - floor_y) / (-d.y),
// and rasterized in floor coordinates (x, z). One instance per light of a group of
// LIGHTS_PER_MASK (one per RGBA channel); the fragment writes 0 into that light's channel,
// and MIN blending keeps the others.
// Prepended by programs.py: #version, LIGHTS_PER_MASK, MIN_DOWNWARD (shadows.py).
in vec3 in_position;

uniform vec3 u_dirs[LIGHTS_PER_MASK];
uniform float u_floor_y;
uniform vec4 u_rect;  // x0, z0, 1/width, 1/depth of the floor area this mask covers

flat out int v_channel;

void main() {
    vec3 d = u_dirs[gl_InstanceID];
    float t = (in_position.y - u_floor_y) / max(-d.y, 1e-4);
    vec3 q = in_position + d * t;
    vec2 uv = (q.xz - u_rect.xy) * u_rect.zw;
    v_channel = gl_InstanceID;
    // Points below the floor project backwards, and lights that travel upward or nearly
    // horizontally (-d.y < MIN_DOWNWARD) light the floor too little to matter: clip them.
    bool drop = t < 0.0 || -d.y < MIN_DOWNWARD;
    gl_Position = vec4(uv * 2.0 - 1.0, drop ? 2.0 : 0.0, 1.0);
}
