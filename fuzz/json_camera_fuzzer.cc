// Fuzzes camera.json: ReadJsonFile + ParseCamera (and the sequence's depth_scale_mm check).
#include "fuzz_util.h"
#include "mbtrack/io/json_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = (mbtrack::fuzz::ScratchDir() / "camera.json").string();
  mbtrack::fuzz::WriteInput(path, data, size);
  mbtrack::fuzz::ExpectCleanFailure(path, [&] {
    const nlohmann::json j = mbtrack::ReadJsonFile(path);
    mbtrack::ParseCamera(j, path);
  });
  return 0;
}
