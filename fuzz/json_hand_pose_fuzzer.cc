// Fuzzes hand pose files (--pose): ReadJsonFile + ParseHandPose.
#include "fuzz_util.h"
#include "mbtrack/io/json_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = (mbtrack::fuzz::ScratchDir() / "pose.json").string();
  mbtrack::fuzz::WriteInput(path, data, size);
  mbtrack::fuzz::ExpectCleanFailure(path, [&] { mbtrack::ParseHandPose(mbtrack::ReadJsonFile(path), path); });
  return 0;
}
