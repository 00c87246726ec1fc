// loom_sim: host tools over the firmware app and the simulation port.
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::printf("usage: loom_sim replay|approach|bench ...\n");
    return 2;
  }
  std::fprintf(stderr, "loom_sim: unknown command '%s'\n", argv[1]);
  return 2;
}
