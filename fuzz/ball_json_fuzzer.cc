// Fuzzes the ball's JSON files: the first byte picks a throw file (fit or ground truth) or a
// camera list; the rest is the file.
#include "fuzz_util.h"
#include "mbtrack/io/ball_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  namespace fz = mbtrack::fuzz;
  if (size == 0) return 0;
  const std::string path = (fz::ScratchDir() / "ball.json").string();
  fz::WriteInput(path, data + 1, size - 1);
  fz::ExpectCleanFailure(path, [&] {
    if (data[0] % 2 == 0) {
      mbtrack::ReadBallThrow(path);
    } else {
      mbtrack::ReadBallCameras(path);
    }
  });
  return 0;
}
