// GPAA (see gpaa.vert). The edge cuts this pixel's square; the part on the far side of
// the edge from the pixel's centre (its exact area, a box filter of the half-plane) belongs
// to the surface the pixels across the edge show. The pixel becomes the mix of its own
// colour and that of the nearest pixel across the edge (along the axis the edge crosses
// most) by that area, in display values as an RGBA8 multisample resolve blends.
flat in vec3 v_line;
uniform sampler2D u_frame;  // the frame before the lines; texel = window pixel
out vec4 f_color;

// The fraction of a unit pixel square on the side n.x > s of a line through its centre's
// frame, n a unit normal with components u >= v (absolute values).
float beyond(float s, float u, float v) {
    float w = 0.5 * (u + v);
    float m = 0.5 * (u - v);
    if (s >= w) return 0.0;
    if (s <= -w) return 1.0;
    if (abs(s) <= m) return 0.5 - s / u;
    float corner = 0.5 / max(u * v, 1e-6);
    return s > 0.0 ? (w - s) * (w - s) * corner : 1.0 - (w + s) * (w + s) * corner;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec3 own = texelFetch(u_frame, p, 0).rgb;
    float len = length(v_line.xy);
    if (len < 1e-12) {
        f_color = vec4(own, 1.0);
        return;
    }
    vec2 n = v_line.xy / len;
    float t = dot(n, gl_FragCoord.xy) + v_line.z / len;  // the centre's signed distance
    float u = max(abs(n.x), abs(n.y));
    float v = min(abs(n.x), abs(n.y));
    // Area on the side the centre is not on.
    float positive = beyond(-t, u, v);
    float cover = t > 0.0 ? 1.0 - positive : positive;
    // Pixels the edge does not cut are left to other edges (a board's crease and its
    // silhouette can be a pixel apart).
    if (cover < 1.0 / 512.0) discard;
    // The nearest pixel whose centre is across the edge, along the dominant axis of n.
    bool along_x = abs(n.x) >= abs(n.y);
    float toward = -sign(t) * sign(along_x ? n.x : n.y);
    int steps = int(floor(abs(t) / u)) + 1;
    ivec2 step_px = along_x ? ivec2(int(toward), 0) : ivec2(0, int(toward));
    ivec2 q = clamp(p + step_px * steps, ivec2(0), textureSize(u_frame, 0) - 1);
    vec3 other = texelFetch(u_frame, q, 0).rgb;
    f_color = vec4(mix(own, other, cover), 1.0);
}
