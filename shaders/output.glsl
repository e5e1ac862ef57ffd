// The display transform, applied once to every lit pixel (the scene's main passes, this
// renderer's and the baseline's, and the sky's ground): linear light times the exposure,
// a tone map, then the sRGB encode. TONE_MAP is one of TONE_MAP_NONE, TONE_MAP_NEUTRAL,
// TONE_MAP_ACES (ToneMap in game.config.schema; programs.py defines the names).

uniform float u_exposure;  // 2^EV, a plain multiplier

#if TONE_MAP == TONE_MAP_NEUTRAL
// Khronos PBR Neutral (the Khronos 3D Commerce tone mapper): a small toe that lifts the
// black level's offset, linear up to 0.76, then the peak channel compressed toward 1 with
// the hue kept, desaturating toward white only as much as the compression requires.
vec3 tone_map(vec3 c) {
    const float start = 0.8 - 0.04;
    const float desaturation = 0.15;
    float low = min(c.r, min(c.g, c.b));
    float offset = low < 0.08 ? low - 6.25 * low * low : 0.04;
    c -= offset;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < start) return c;
    const float d = 1.0 - start;
    float new_peak = 1.0 - d * d / (peak + d - start);
    c *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(c, vec3(new_peak), g);
}
#elif TONE_MAP == TONE_MAP_ACES
// ACES filmic, Stephen Hill's fit: sRGB -> the RRT's working space, a rational fit of the
// reference rendering and output transforms, back to sRGB primaries. Matrices by rows.
vec3 tone_map(vec3 c) {
    vec3 a = vec3(dot(vec3(0.59719, 0.35458, 0.04823), c),
                  dot(vec3(0.07600, 0.90834, 0.01566), c),
                  dot(vec3(0.02840, 0.13383, 0.83777), c));
    vec3 fit = (a * (a + 0.0245786) - 0.000090537) / (a * (0.983729 * a + 0.4329510) + 0.238081);
    return vec3(dot(vec3(1.60475, -0.53108, -0.07367), fit),
                dot(vec3(-0.10208, 1.10813, -0.00605), fit),
                dot(vec3(-0.00327, -0.07276, 1.07602), fit));
}
#else
// NONE: clamp only, so linear values in 0..1 encode exactly.
vec3 tone_map(vec3 c) { return c; }
#endif

// The sRGB transfer function (IEC 61966-2-1) on 0..1. Its power segment, 1.055 c^(1/2.4)
// - 0.055, as a degree-4 polynomial in t = c^(1/4) (two square roots; least squares on
// Chebyshev nodes over the segment): at most 0.022 of an 8-bit step from the power, and
// 0.4 % of uniformly spread values round to the next 8-bit step (none of the 256 levels
// does: tests/render/test_display_encode.py). pow() is exp2(log2()) on a CPU rasterizer:
// this encode costs it less than half as much (bench/overhead.md, "steps").
vec3 srgb_encode(vec3 c) {
    vec3 t = sqrt(sqrt(c));
    vec3 hi = -0.065230510 + t * (0.200517915 + t * (1.112023287 + t * (-0.324806243
        + t * 0.077550308)));
    return mix(hi, c * 12.92, lessThanEqual(c, vec3(0.0031308)));
}

vec3 srgb_decode(vec3 c) {
    vec3 hi = pow((c + 0.055) / 1.055, vec3(2.4));
    return mix(hi, c / 12.92, lessThanEqual(c, vec3(0.04045)));
}

// Linear scene light -> the display value written to the RGBA8 target.
vec3 to_display(vec3 linear) {
    return srgb_encode(clamp(tone_map(max(linear, 0.0) * u_exposure), 0.0, 1.0));
}
