// make_dummy_oni OUT.oni [FRAMES [unplayable]]: an OpenNI recording of OpenNI2's DummyDevice for
// the command-line tests (tests/cli_tests/openni.sh); see mbtrack_testing/dummy_oni.h.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mbtrack_testing/dummy_oni.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: make_dummy_oni OUT.oni [FRAMES [unplayable]]\n");
    return 2;
  }
  mbtrack::testing::DummyOniOptions o;
  if (argc > 2) o.frames = std::atoi(argv[2]);
  if (argc > 3) o.playable = std::string(argv[3]) != "unplayable";
  const std::string error = mbtrack::testing::RecordDummyOni(argv[1], o);
  if (!error.empty()) {
    std::fprintf(stderr, "make_dummy_oni: %s\n", error.c_str());
    return 1;
  }
  return 0;
}
