// Depth only; the colour output is unused (the framebuffer has no colour attachment).
void main() {
}
