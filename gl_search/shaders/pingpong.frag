// Ping-pong search (thesis 2.2.1.2, appendix A.2), one fragment per lane. Lane s of cell
// (group g, normal j) reads its running (best, second, slot) from the previous pass's textures,
// folds in slots begin + u_pass_begin + s, + s + S, ... of this pass's batch, and writes the
// new state to the other pair of textures. Strict > keeps the earliest slot on equal values.
uniform samplerBuffer u_slots;     // (M) Slot.position
uniform usamplerBuffer u_groups;   // (G) GroupRange as uvec4
uniform samplerBuffer u_normals;   // (k) vec4
uniform sampler2D u_prev_best;     // RG32F: best, second
uniform usampler2D u_prev_slot;    // R32UI: slot of best
uniform int u_width;               // lanes per row
uniform int u_lanes;               // cells * lanes_per_cell
uniform int u_lanes_per_cell;
uniform int u_num_normals;
uniform int u_pass_begin;          // this pass covers slots [begin + u_pass_begin, + u_pass_count) of every group
uniform int u_pass_count;

layout(location = 0) out vec2 o_best;
layout(location = 1) out uint o_slot;

void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  vec2 state = texelFetch(u_prev_best, pixel, 0).xy;
  uint slot = texelFetch(u_prev_slot, pixel, 0).x;
  int lane = pixel.y * u_width + pixel.x;
  if (lane < u_lanes) {
    int cell = lane / u_lanes_per_cell;
    int part = lane - cell * u_lanes_per_cell;
    int g = cell / u_num_normals;
    int j = cell - g * u_num_normals;
    uvec4 range = texelFetch(u_groups, g);
    vec3 n = texelFetch(u_normals, j).xyz;
    int first = int(range.x) + u_pass_begin;
    int end = min(int(range.y), first + u_pass_count);
    float best = state.x;
    float second = state.y;
    for (int i = first + part; i < end; i += u_lanes_per_cell) {
      vec3 p = texelFetch(u_slots, i).xyz;
      float f = (n.x * p.x + n.y * p.y) + n.z * p.z;
      if (f > best) {
        second = best;
        best = f;
        slot = uint(i);
      } else if (f > second) {
        second = f;
      }
    }
    state = vec2(best, second);
  }
  o_best = state;
  o_slot = slot;
}
