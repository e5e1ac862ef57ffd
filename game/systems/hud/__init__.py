"""HUD text (pyglet labels), the help overlay and the Dear ImGui editing panel."""
