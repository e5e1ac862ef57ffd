// The editing panel (Dear ImGui): 2D vertices in display units, textured by the font atlas.
uniform mat4 projection;
in vec2 in_pos;
in vec2 in_uv;
in vec4 in_color;
out vec2 uv;
out vec4 color;

void main() {
    uv = in_uv;
    color = in_color;
    gl_Position = projection * vec4(in_pos, 0.0, 1.0);
}
