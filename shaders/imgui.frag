uniform sampler2D atlas;
in vec2 uv;
in vec4 color;
out vec4 frag;

void main() {
    frag = color * texture(atlas, uv);
}
