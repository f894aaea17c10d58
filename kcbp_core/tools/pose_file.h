// Pose files of `kcbp collide`: one pose of B in A's frame per line, "x y z qw qx qy qz"
// (quaternion normalised on reading). Blank lines and lines starting with '#' are skipped.
// Non-finite numbers are kept, so that the query reports them (a NaN pose is an error there).
#pragma once
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kcbp/collide.h"
#include "kcbp/error.h"

namespace kcbp::cli {

// Rotation of a unit quaternion (w, x, y, z); the caller normalises.
inline glm::dmat3 quat_to_matrix(double w, double x, double y, double z) {
  glm::dmat3 m;
  m[0] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)};  // columns
  m[1] = {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)};
  m[2] = {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
  return m;
}

inline std::vector<Pose> read_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("pose file '" + path + "': cannot open");
  std::vector<Pose> poses;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double v[7];
    for (double& x : v) {
      std::string tok;
      if (!(s >> tok)) throw InputError("pose file '" + path + "' line " + std::to_string(n) + ": expected 7 numbers x y z qw qx qy qz");
      char* end = nullptr;
      x = std::strtod(tok.c_str(), &end);
      if (*end) throw InputError("pose file '" + path + "' line " + std::to_string(n) + ": '" + tok + "' is not a number");
    }
    std::string extra;
    if (s >> extra) throw InputError("pose file '" + path + "' line " + std::to_string(n) + ": more than 7 numbers");
    Pose p;
    p.translation = {v[0], v[1], v[2]};
    const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
    if (norm == 0) throw InputError("pose file '" + path + "' line " + std::to_string(n) + ": zero quaternion");
    // norm > 0 (or NaN, which propagates into the pose and is reported by the query).
    p.rotation = quat_to_matrix(v[3] / norm, v[4] / norm, v[5] / norm, v[6] / norm);
    poses.push_back(p);
  }
  return poses;
}

}  // namespace kcbp::cli
