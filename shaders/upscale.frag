// The scene drawn at the render scale, brought up to the window's pixels in one pass.
// Vertex stage: screen.vert (v_uv spans the source texture). Variants (upscale.py):
//   UPSCALE_BILINEAR  one bilinear tap.
//   UPSCALE_EASU      edge-adaptive spatial upsampling after AMD FSR 1's EASU, written from
//                     its published description: 12 source texels around the output
//                     point (the 2x2 quad that holds it and the two beyond each side),
//                     weighted by a Lanczos-2-like kernel that is rotated to the local
//                     luma gradient, narrowed across an edge and stretched along it, then
//                     clamped to the quad's range (no ringing).
//   SHARPEN 1         (with EASU) then contrast-adaptive sharpening after FSR 1's RCAS: the pixel
//                     pushed away from the mean of its four neighbours (one output pixel
//                     away) by a negative lobe, limited per pixel so that no channel leaves
//                     0..1. RCAS runs as a second pass over the upscaled image; here the
//                     neighbours are read bilinearly from the 12 texels already fetched, so
//                     the upscale stays one pass.
in vec2 v_uv;
uniform sampler2D u_image;
uniform vec2 u_source_size;  // the source's texels
uniform vec2 u_step;         // one output pixel in source texels (the scale, <= 1)
out vec4 f_color;

#define UPSCALE_BILINEAR 0
#define UPSCALE_EASU 1
#ifndef SHARPEN
#define SHARPEN 0
#endif
// The strongest lobe (FSR's RCAS limit, 1/4 - 1/16) and the sharpness (2^-stops, 0.2 stops).
#define SHARP_LIMIT 0.1875
#ifndef SHARPNESS
#define SHARPNESS 0.87
#endif

#if UPSCALE == UPSCALE_BILINEAR
void main() { f_color = vec4(texture(u_image, v_uv).rgb, 1.0); }
#else

ivec2 g_last;
vec3 tap(ivec2 p) { return texelFetch(u_image, clamp(p, ivec2(0), g_last), 0).rgb; }

// Luma as EASU weighs it: 0.5 r + g + 0.5 b (0..2).
float luma(vec3 c) { return c.g + 0.5 * (c.r + c.b); }

// One quad texel's say in the gradient: its cross (up, left, centre, right, down) gives a
// direction and how edge-like it is (1 where both sides step the same way, 0 for a
// one-texel line or noise), weighted by the texel's bilinear weight w.
void edge(inout vec2 dir, inout float len, float w, float up, float left, float c, float right,
          float down) {
    float dx = right - left;
    float sx = max(abs(right - c), abs(c - left));
    float lx = sx > 0.0 ? clamp(abs(dx) / sx, 0.0, 1.0) : 0.0;
    float dy = down - up;
    float sy = max(abs(down - c), abs(c - up));
    float ly = sy > 0.0 ? clamp(abs(dy) / sy, 0.0, 1.0) : 0.0;
    dir += vec2(dx, dy) * w;
    len += (lx * lx + ly * ly) * w;
}

// A texel at offset `off` (texels, from the output point) into the weighted sum.
void weigh(inout vec3 sum, inout float total, vec2 off, vec2 dir, vec2 len2, float lob,
           float clip, vec3 c) {
    vec2 v = vec2(dot(off, dir), dot(off, vec2(-dir.y, dir.x))) * len2;
    float d2 = min(dot(v, v), clip);
    // Lanczos-2 approximated without trigonometry: a window (25/16 (2/5 d2 - 1)^2 - 9/16)
    // times a base (lob d2 - 1)^2 whose lobe narrows as lob falls.
    float wb = 0.4 * d2 - 1.0;
    float wa = lob * d2 - 1.0;
    float w = (1.5625 * wb * wb - 0.5625) * (wa * wa);
    sum += c * w;
    total += w;
}

void main() {
    g_last = ivec2(u_source_size) - 1;
    vec2 p = v_uv * u_source_size - 0.5;
    vec2 fp = floor(p);
    vec2 pp = p - fp;
    ivec2 o = ivec2(fp);
    //      b c
    //    e f g h
    //    i j k l
    //      n o
    vec3 b = tap(o + ivec2(0, -1)), c = tap(o + ivec2(1, -1));
    vec3 e = tap(o + ivec2(-1, 0)), f = tap(o), g = tap(o + ivec2(1, 0)), h = tap(o + ivec2(2, 0));
    vec3 i = tap(o + ivec2(-1, 1)), j = tap(o + ivec2(0, 1)), k = tap(o + ivec2(1, 1));
    vec3 l = tap(o + ivec2(2, 1));
    vec3 n = tap(o + ivec2(0, 2)), oo = tap(o + ivec2(1, 2));
    float lb = luma(b), lc = luma(c), le = luma(e), lf = luma(f), lg = luma(g), lh = luma(h);
    float li = luma(i), lj = luma(j), lk = luma(k), ll = luma(l), ln = luma(n), lo = luma(oo);

    vec2 dir = vec2(0.0);
    float len = 0.0;
    edge(dir, len, (1.0 - pp.x) * (1.0 - pp.y), lb, le, lf, lg, lj);
    edge(dir, len, pp.x * (1.0 - pp.y), lc, lf, lg, lh, lk);
    edge(dir, len, (1.0 - pp.x) * pp.y, lf, li, lj, lk, ln);
    edge(dir, len, pp.x * pp.y, lg, lj, lk, ll, lo);

    float d2 = dot(dir, dir);
    dir = d2 < 1.0 / 32768.0 ? vec2(1.0, 0.0) : dir * inversesqrt(d2);
    len = 0.25 * len * len;  // (len / 2)^2: 0 flat or thin, 1 a clean edge
    // 1 along an axis, sqrt(2) on a diagonal: the kernel reaches the square's corners.
    float stretch = 1.0 / max(abs(dir.x), abs(dir.y));
    vec2 len2 = vec2(1.0 + (stretch - 1.0) * len, 1.0 - 0.5 * len);
    float lob = 0.5 + (0.21 - 0.5) * len;
    float clip = 1.0 / lob;

    vec3 sum = vec3(0.0);
    float total = 0.0;
    weigh(sum, total, vec2(0.0, -1.0) - pp, dir, len2, lob, clip, b);
    weigh(sum, total, vec2(1.0, -1.0) - pp, dir, len2, lob, clip, c);
    weigh(sum, total, vec2(-1.0, 0.0) - pp, dir, len2, lob, clip, e);
    weigh(sum, total, vec2(0.0, 0.0) - pp, dir, len2, lob, clip, f);
    weigh(sum, total, vec2(1.0, 0.0) - pp, dir, len2, lob, clip, g);
    weigh(sum, total, vec2(2.0, 0.0) - pp, dir, len2, lob, clip, h);
    weigh(sum, total, vec2(-1.0, 1.0) - pp, dir, len2, lob, clip, i);
    weigh(sum, total, vec2(0.0, 1.0) - pp, dir, len2, lob, clip, j);
    weigh(sum, total, vec2(1.0, 1.0) - pp, dir, len2, lob, clip, k);
    weigh(sum, total, vec2(2.0, 1.0) - pp, dir, len2, lob, clip, l);
    weigh(sum, total, vec2(0.0, 2.0) - pp, dir, len2, lob, clip, n);
    weigh(sum, total, vec2(1.0, 2.0) - pp, dir, len2, lob, clip, oo);
    vec3 lo4 = min(min(f, g), min(j, k));
    vec3 hi4 = max(max(f, g), max(j, k));
    vec3 col = clamp(sum / total, lo4, hi4);

#if SHARPEN
    // The four neighbours, bilinear from the taps: left and right on rows 0..1 (e..l),
    // up and down on columns 0..1 (b, c .. n, o); each lies within them for u_step <= 1.
    vec3 ring[4];
    for (int q = 0; q < 4; ++q) {
        vec2 at = pp + (q == 0 ? vec2(-u_step.x, 0.0) : q == 1 ? vec2(u_step.x, 0.0)
                        : q == 2 ? vec2(0.0, -u_step.y) : vec2(0.0, u_step.y));
        vec2 base = floor(at);
        vec2 t = at - base;
        vec3 r0, r1;
        if (q < 2) {  // rows 0 and 1, columns base.x .. base.x + 1 (from -1 .. 2)
            vec3 row0[4] = vec3[](e, f, g, h);
            vec3 row1[4] = vec3[](i, j, k, l);
            int x = int(base.x) + 1;
            r0 = mix(row0[x], row0[x + 1], t.x);
            r1 = mix(row1[x], row1[x + 1], t.x);
            ring[q] = mix(r0, r1, t.y);
        } else {  // columns 0 and 1, rows base.y .. base.y + 1 (from -1 .. 2)
            vec3 col0[4] = vec3[](b, f, j, n);
            vec3 col1[4] = vec3[](c, g, k, oo);
            int y = int(base.y) + 1;
            r0 = mix(col0[y], col0[y + 1], t.y);
            r1 = mix(col1[y], col1[y + 1], t.y);
            ring[q] = mix(r0, r1, t.x);
        }
    }
    vec3 rlo = min(min(ring[0], ring[1]), min(ring[2], ring[3]));
    vec3 rhi = max(max(ring[0], ring[1]), max(ring[2], ring[3]));
    // The lobe that would take a channel to 0 or to 1 bounds how far it may go (RCAS).
    vec3 hit_lo = min(rlo, col) / max(4.0 * rhi, 1e-5);
    vec3 hit_hi = (1.0 - max(rhi, col)) / min(4.0 * min(rlo, col) - 4.0, -1e-5);
    vec3 lobes = max(-hit_lo, hit_hi);
    float lobe = max(-SHARP_LIMIT, min(max(lobes.r, max(lobes.g, lobes.b)), 0.0)) * SHARPNESS;
    vec3 sum4 = ring[0] + ring[1] + ring[2] + ring[3];
    col = clamp((lobe * sum4 + col) / (4.0 * lobe + 1.0), 0.0, 1.0);
#endif
    f_color = vec4(col, 1.0);
}
#endif
