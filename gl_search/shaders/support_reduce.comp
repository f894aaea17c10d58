// Compute-shader search: the parallel reduction of thesis 2.2.2 (CUDA) in GLSL 4.3. Work group
// (group g, normal block b, slice s) has KCBP_REDUCE_THREADS threads; each keeps the top two of
// KCBP_REDUCE_NORMALS normals over its strided share of the slice, then a tree in shared memory
// halves the threads log2(T) times (thread t merges t + stride), and thread 0 writes one TopTwo
// per normal to partials[(g * k + j) * slices + s]; the host merges the slices.
layout(local_size_x = KCBP_REDUCE_THREADS) in;

layout(std430, binding = 0) readonly buffer Slots { Slot slots[]; };
layout(std430, binding = 1) readonly buffer Groups { GroupRange groups[]; };
layout(std430, binding = 2) readonly buffer Normals { vec4 normals[]; };
layout(std430, binding = 3) writeonly buffer Partials { TopTwo partials[]; };
layout(std140, binding = 0) uniform Params { ReduceParams params; };

const uint T = uint(KCBP_REDUCE_THREADS);
const uint NB = uint(KCBP_REDUCE_NORMALS);
shared float s_best[KCBP_REDUCE_NORMALS * KCBP_REDUCE_THREADS];
shared float s_second[KCBP_REDUCE_NORMALS * KCBP_REDUCE_THREADS];
shared uint s_slot[KCBP_REDUCE_NORMALS * KCBP_REDUCE_THREADS];

void main() {
  uint wg = gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x;
  if (wg >= params.total_workgroups) return;  // the same for every thread of the group
  uint slice = wg % params.slices;
  uint rest = wg / params.slices;
  uint block = rest % params.normal_blocks;
  uint g = rest / params.normal_blocks;
  uint t = gl_LocalInvocationID.x;
  float minus_inf = uintBitsToFloat(0xff800000u);

  vec3 n[KCBP_REDUCE_NORMALS];
  float best[KCBP_REDUCE_NORMALS];
  float second[KCBP_REDUCE_NORMALS];
  uint slot[KCBP_REDUCE_NORMALS];
  for (uint b = 0u; b < NB; ++b) {
    uint j = block * NB + b;
    n[b] = j < params.num_normals ? normals[j].xyz : vec3(0.0);
    best[b] = minus_inf;
    second[b] = minus_inf;
    slot[b] = kInvalidSlot;
  }

  GroupRange range = groups[g];
  uint first = range.begin + slice * params.slots_per_slice;
  uint end = min(range.end, first + params.slots_per_slice);
  for (uint i = first + t; i < end; i += T) {
    vec3 p = slots[i].position.xyz;
    for (uint b = 0u; b < NB; ++b) {
      float f = (n[b].x * p.x + n[b].y * p.y) + n[b].z * p.z;
      if (f > best[b]) {
        second[b] = best[b];
        best[b] = f;
        slot[b] = i;
      } else if (f > second[b]) {
        second[b] = f;
      }
    }
  }
  for (uint b = 0u; b < NB; ++b) {
    s_best[b * T + t] = best[b];
    s_second[b * T + t] = second[b];
    s_slot[b * T + t] = slot[b];
  }
  barrier();
  for (uint stride = T / 2u; stride > 0u; stride >>= 1u) {
    if (t < stride) {
      for (uint b = 0u; b < NB; ++b) {
        uint a = b * T + t;
        uint o = a + stride;
        bool other_wins = s_best[o] > s_best[a] || (s_best[o] == s_best[a] && s_slot[o] < s_slot[a]);
        float loser = other_wins ? s_best[a] : s_best[o];
        s_second[a] = max(max(s_second[a], s_second[o]), loser);
        if (other_wins) {
          s_best[a] = s_best[o];
          s_slot[a] = s_slot[o];
        }
      }
    }
    barrier();
  }
  if (t == 0u) {
    for (uint b = 0u; b < NB; ++b) {
      uint j = block * NB + b;
      if (j < params.num_normals)
        partials[(g * params.num_normals + j) * params.slices + slice] = TopTwo(s_best[b * T], s_second[b * T], s_slot[b * T], 0u);
    }
  }
}
