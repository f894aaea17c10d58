// libFuzzer: arbitrary bytes as a mesh file (the first byte picks the format) through to a k-CBP.
// Every input must end in a polytope or an InputError; anything else is a bug.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "kcbp/build.h"
#include "kcbp/error.h"
#include "kcbp/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".obj", ".stl", ".ply", ".off", ".xyz"};
  const std::string path = (std::filesystem::temp_directory_path() / ("kcbp_fuzz_" + std::to_string(getpid()) + kExt[data[0] % 5])).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try {
    const kcbp::TriMesh mesh = kcbp::read_mesh(path);
    kcbp::BuildOptions options;
    options.k = 4 + data[0] % 23;
    options.refine_iterations = 5;
    const kcbp::BuildResult r = kcbp::build_kcbp(mesh.vertices, options, path);
    if (!(r.polytope.volume > 0)) __builtin_trap();  // a k-CBP of a set with volume has volume
  } catch (const kcbp::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
