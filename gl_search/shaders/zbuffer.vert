// Depth-buffer search (thesis 2.2.1.1, appendix A.1), instanced over the normals: instance j
// draws every slot as a point onto its cell (group g, normal j), at depth -f / L so that the
// largest projection f has the smallest depth and GL_LESS keeps it (the first drawn on a tie).
// In the second pass each cell's winner is moved off screen, so the depth left is the runner-up.
layout(location = 0) in vec4 a_slot;  // Slot.position: xyz centred point, w group id

uniform samplerBuffer u_normals;      // (k) vec4
uniform usamplerBuffer u_groups;      // (G) GroupRange as uvec4
uniform usampler2D u_winner;          // first pass's slot per cell (read in the second pass)
uniform int u_skip_winner;
uniform int u_num_normals;
uniform int u_width;                  // cells per row of the target
uniform vec2 u_target_size;

flat out uint v_slot;

void main() {
  int j = gl_InstanceID;
  int g = int(a_slot.w);
  int cell = g * u_num_normals + j;
  ivec2 pixel = ivec2(cell % u_width, cell / u_width);
  v_slot = uint(gl_VertexID);
  if (u_skip_winner != 0 && texelFetch(u_winner, pixel, 0).x == v_slot) {
    gl_Position = vec4(2.0, 2.0, 0.0, 1.0);  // outside the view: clipped
    return;
  }
  vec3 n = texelFetch(u_normals, j).xyz;
  float f = (n.x * a_slot.x + n.y * a_slot.y) + n.z * a_slot.z;
  float depth_scale = uintBitsToFloat(texelFetch(u_groups, g).z);
  gl_Position = vec4((vec2(pixel) + 0.5) / u_target_size * 2.0 - 1.0, -f * depth_scale, 1.0);
}
