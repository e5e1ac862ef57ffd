// Fill-rate probe: a constant colour (SHADOW_TAP 0), or one hardware-compare 2x2 shadow tap
// (sampler2DShadow, LINEAR) per pixel, as the main pass's depth-map look-ups do.
// Prepended by programs.py: #version, SHADOW_TAP.
out vec4 f_color;
#if SHADOW_TAP
uniform sampler2DShadow u_shadow;
uniform vec2 u_inv_size;
#endif

void main() {
#if SHADOW_TAP
    vec2 uv = gl_FragCoord.xy * u_inv_size;
    f_color = vec4(vec3(texture(u_shadow, vec3(uv, 0.5))), 1.0);
#else
    f_color = vec4(0.5, 0.5, 0.5, 1.0);
#endif
}
