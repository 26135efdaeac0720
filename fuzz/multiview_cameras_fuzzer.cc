// Fuzzes a multi-view folder's cameras.json: ReadCameraRig (a list of cameras, each with
// intrinsics and a rigid 4x4 cam_from_world in mm; io/multiview.h).
#include "fuzz_util.h"
#include "mbtrack/io/multiview.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = (mbtrack::fuzz::ScratchDir() / "cameras.json").string();
  mbtrack::fuzz::WriteInput(path, data, size);
  mbtrack::fuzz::ExpectCleanFailure(path, [&] { mbtrack::ReadCameraRig(path); });
  return 0;
}
