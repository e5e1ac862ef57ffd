// Depth in 0..1 packed into RGBA8 (base 255 digits), as the original did for GL ES 2 era
// hardware without depth textures.
out vec4 f_packed;

void main() {
    vec4 enc = fract(gl_FragCoord.z * vec4(1.0, 255.0, 65025.0, 16581375.0));
    enc -= enc.yzww * vec4(1.0 / 255.0, 1.0 / 255.0, 1.0 / 255.0, 0.0);
    f_packed = enc;
}
