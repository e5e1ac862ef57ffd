// GPAA (see gpaa.vert). A line rasterizes one pixel per column (or row, for steep edges):
// the one whose centre lies within half a pixel of the edge across the line. The edge
// splits that pixel; the part beyond the edge, 0.5 - |offset| of it, belongs to the surface
// the neighbouring pixel across the edge shows. One bilinear fetch of the frame's copy at
// the pixel centre moved that far toward the neighbour blends the two by exactly that
// coverage (display values, as an RGBA8 multisample resolve blends).
flat in vec3 v_line;
uniform sampler2D u_frame;  // the frame before the lines; texel = window pixel
out vec4 f_color;

void main() {
    vec2 p = gl_FragCoord.xy;
    vec3 l = v_line;
    float offset;
    vec2 across;
    if (abs(l.y) >= abs(l.x)) {  // mostly horizontal: where the edge crosses this column
        offset = -(l.x * p.x + l.z) / l.y - p.y;
        across = vec2(0.0, 1.0);
    } else {
        offset = -(l.y * p.y + l.z) / l.x - p.x;
        across = vec2(1.0, 0.0);
    }
    float cover = clamp(0.5 - abs(offset), 0.0, 0.5);
    vec2 uv = (p + across * (sign(offset) * cover)) / vec2(textureSize(u_frame, 0));
    f_color = vec4(texture(u_frame, uv).rgb, 1.0);
}
