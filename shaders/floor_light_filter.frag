// The floor light map prefiltered for the floor's PCF (floor_light.py, FloorLight.prefilter):
// texel k of the output holds the mean of the K x K light-map texels around the corner
// after texel k (K = PCF_K, even), which is what the floor's K x K taps one texel apart
// average when centred on that corner. Each bilinear tap on a corner is the mean of its
// 2 x 2 texels, so (K/2)^2 taps two texels apart cover the block. The floor then reads one
// bilinear tap half a texel back: at texel centres and corners it equals the K x K taps
// exactly, in between it is the linear instead of the quadratic blend of the same values.
// Vertex stage: screen.vert (a quad over the used part of the map).
uniform sampler2D u_map;
uniform vec2 u_texel;  // one light-map texel in uv
out vec4 f_out;

#define PAIRS (PCF_K / 2)

void main() {
    vec2 first = gl_FragCoord.xy + 1.5 - float(PCF_K) * 0.5;  // texels, first corner
    vec4 sum = vec4(0.0);
    for (int y = 0; y < PAIRS; ++y)
        for (int x = 0; x < PAIRS; ++x)
            sum += texture(u_map, (first + 2.0 * vec2(x, y)) * u_texel);
    f_out = sum / float(PAIRS * PAIRS);
}
