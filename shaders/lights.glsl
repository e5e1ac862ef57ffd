// Every light's data for the main pass, in one uniform block that Python writes once a
// frame for all programs (game/systems/render/light_block.py holds the same layout):
// std140, MAX_LIGHTS entries whatever NUM_LIGHTS, bound at LIGHTS_BINDING.
layout(std140) uniform Lights {
    vec4 to_light[MAX_LIGHTS];       // xyz: unit vector toward the light; w: receivers'
                                     // normal offset in metres (depth maps)
    vec4 radiance[MAX_LIGHTS];       // rgb: power * colour
    mat4 shadow_matrix[MAX_LIGHTS];  // world -> (u, v, depth) in the light's depth map
    vec4 shadow_clamp[MAX_LIGHTS];   // its look-ups' clamp in a shared texture (u0 v0 u1 v1)
} u_light_block;
