// Doubles to floats rounded outward, for bounds kept in float: a box, slab or certificate that
// holds the double one. Shared by the BVH build and the candidate lists; not installed.
#pragma once
#include <cstdint>
#include <cstring>

namespace kcbp::detail {

// The next float up from f. Without branches on the rounding (the float is below d about half
// the time, unpredictably: measured, a branch there was a tenth of a 5k-triangle build): the next
// float is one step of the bit pattern away from zero for f > 0, towards it for f < 0, the
// smallest subnormal from zero.
inline float next_float_up(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  const uint32_t up = f > 0 ? u + 1 : f < 0 ? u - 1 : 1u;
  float g;
  std::memcpy(&g, &up, 4);
  return g;
}

// The float nearest d from above (round_up) or below (round_down); NaN and infinities stay.
inline float round_up(double d) {
  const float f = static_cast<float>(d);
  return static_cast<double>(f) < d ? next_float_up(f) : f;
}
inline float round_down(double d) { return -round_up(-d); }

}  // namespace kcbp::detail
