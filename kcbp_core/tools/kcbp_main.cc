// kcbp: the command-line tool. Subcommands live in cmd_*.cc.
#include <cstdio>
#include <cstring>

#include "commands.h"

namespace {
void usage() {
  std::fprintf(stderr,
               "usage: kcbp <command> [options]\n"
               "  build MESH    build a k-CBP (or a k-DOP) of a mesh or point file and report its tightness\n"
#ifdef KCBP_HAVE_COLLIDE_CLI
               "  collide A B   contacts between two meshes at the poses of a file\n"
#endif
               "Run 'kcbp <command> --help' for its options.\n");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage();
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "build")) return kcbp::cli::run_build(argc - 1, argv + 1);
#ifdef KCBP_HAVE_COLLIDE_CLI
  if (!std::strcmp(argv[1], "collide")) return kcbp::cli::run_collide(argc - 1, argv + 1);
#endif
  std::fprintf(stderr, "kcbp: unknown command '%s'\n", argv[1]);
  usage();
  return 2;
}
