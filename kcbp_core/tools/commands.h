// Subcommands of the kcbp CLI. Each returns the process exit code.
#pragma once

namespace kcbp::cli {

int run_build(int argc, char** argv);    // kcbp build MESH ...
int run_collide(int argc, char** argv);  // kcbp collide MESH_A MESH_B --poses FILE ...

}  // namespace kcbp::cli
