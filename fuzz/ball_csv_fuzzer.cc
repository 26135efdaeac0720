// Fuzzes ball observation CSVs: the first byte picks the reader (3D in the project's, TT3D's,
// SpinDOE's or the detected format; 2D `t,u,v`), the rest is the file.
#include "fuzz_util.h"
#include "mbtrack/io/ball_files.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  namespace fz = mbtrack::fuzz;
  if (size == 0) return 0;
  const std::string path = (fz::ScratchDir() / "observations.csv").string();
  fz::WriteInput(path, data + 1, size - 1);
  std::vector<std::string> warnings;
  fz::ExpectCleanFailure(path, [&] {
    switch (data[0] % 5) {
      case 0:
        mbtrack::ReadBallObservations3d(path, mbtrack::BallFileFormat::kCsv, &warnings);
        break;
      case 1:
        mbtrack::ReadBallObservations3d(path, mbtrack::BallFileFormat::kTt3d, &warnings);
        break;
      case 2:
        mbtrack::ReadBallObservations3d(path, mbtrack::BallFileFormat::kSpindoe, &warnings);
        break;
      case 3:
        mbtrack::ReadBallObservations3d(path, mbtrack::DetectBallFileFormat(path), &warnings);
        break;
      default:
        mbtrack::ReadBallObservations2d(path, 0, &warnings);
        break;
    }
  });
  return 0;
}
