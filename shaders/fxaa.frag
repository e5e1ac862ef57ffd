// FXAA (fast approximate antialiasing, after T. Lottes' FXAA 3.11 "quality"): a full-screen
// pass over the finished frame (display values). Where the luma contrast of a pixel and
// its four neighbours is high, it finds the edge's orientation, walks along the edge both
// ways to its ends, and re-samples the frame moved across the edge by the distance to the
// nearer end (long edges blend little at their middle, much at their steps); isolated
// pixels are blended toward their neighbourhood (sub-pixel term). Vertex stage: screen.vert.
in vec2 v_uv;
uniform sampler2D u_image;
uniform vec2 u_texel;  // 1 / the image's size
out vec4 f_color;

#define EDGE_MIN 0.0312
#define EDGE_REL 0.125
#define SUBPIXEL 0.75
#define STEPS 8

float luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }
float luma_at(vec2 uv) { return luma(textureLod(u_image, uv, 0.0).rgb); }

void main() {
    const float step_size[STEPS] = float[](1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 4.0, 8.0);
    vec2 uv = v_uv;
    vec3 rgb = textureLod(u_image, uv, 0.0).rgb;
    float m = luma(rgb);
    float n = luma_at(uv + vec2(0.0, u_texel.y));
    float s = luma_at(uv - vec2(0.0, u_texel.y));
    float e = luma_at(uv + vec2(u_texel.x, 0.0));
    float w = luma_at(uv - vec2(u_texel.x, 0.0));
    float hi = max(m, max(max(n, s), max(e, w)));
    float lo = min(m, min(min(n, s), min(e, w)));
    float range = hi - lo;
    if (range < max(EDGE_MIN, hi * EDGE_REL)) {
        f_color = vec4(rgb, 1.0);
        return;
    }
    float ne = luma_at(uv + u_texel);
    float sw = luma_at(uv - u_texel);
    float nw = luma_at(uv + vec2(-u_texel.x, u_texel.y));
    float se = luma_at(uv + vec2(u_texel.x, -u_texel.y));
    // How far the centre stands out from its 3x3 neighbourhood (sub-pixel aliasing).
    float mean = (2.0 * (n + s + e + w) + ne + nw + se + sw) / 12.0;
    float sub = smoothstep(0.0, 1.0, clamp(abs(mean - m) / range, 0.0, 1.0));
    sub = sub * sub * SUBPIXEL;
    // An edge along x changes luma across rows: compare second differences.
    float along_x = abs(nw + ne - 2.0 * n) + 2.0 * abs(w + e - 2.0 * m) + abs(sw + se - 2.0 * s);
    float along_y = abs(nw + sw - 2.0 * w) + 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e);
    bool horizontal = along_x >= along_y;
    float l_pos = horizontal ? n : e;
    float l_neg = horizontal ? s : w;
    bool neg = abs(l_neg - m) >= abs(l_pos - m);
    float gradient = 0.25 * max(abs(l_neg - m), abs(l_pos - m));
    float across = (horizontal ? u_texel.y : u_texel.x) * (neg ? -1.0 : 1.0);
    float l_edge = 0.5 * (m + (neg ? l_neg : l_pos));
    vec2 step_along = horizontal ? vec2(u_texel.x, 0.0) : vec2(0.0, u_texel.y);
    vec2 on_edge = uv + (horizontal ? vec2(0.0, 0.5 * across) : vec2(0.5 * across, 0.0));
    vec2 uv1 = on_edge - step_along;
    vec2 uv2 = on_edge + step_along;
    float d1 = luma_at(uv1) - l_edge;
    float d2 = luma_at(uv2) - l_edge;
    bool end1 = abs(d1) >= gradient;
    bool end2 = abs(d2) >= gradient;
    for (int i = 1; i < STEPS; ++i) {
        if (!end1) {
            uv1 -= step_along * step_size[i];
            d1 = luma_at(uv1) - l_edge;
            end1 = abs(d1) >= gradient;
        }
        if (!end2) {
            uv2 += step_along * step_size[i];
            d2 = luma_at(uv2) - l_edge;
            end2 = abs(d2) >= gradient;
        }
        if (end1 && end2) break;
    }
    float dist1 = horizontal ? uv.x - uv1.x : uv.y - uv1.y;
    float dist2 = horizontal ? uv2.x - uv.x : uv2.y - uv.y;
    bool first = dist1 < dist2;
    // Blend only on the side of the nearer end where the edge actually steps toward us.
    bool steps_here = ((first ? d1 : d2) < 0.0) != (m < l_edge);
    float edge_blend = steps_here ? 0.5 - min(dist1, dist2) / (dist1 + dist2) : 0.0;
    float offset = max(edge_blend, sub) * across;
    vec2 moved = uv + (horizontal ? vec2(0.0, offset) : vec2(offset, 0.0));
    f_color = vec4(textureLod(u_image, moved, 0.0).rgb, 1.0);
}
