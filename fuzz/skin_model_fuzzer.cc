// Fuzzes skin model files (--skin-model): ReadSkinModel.
#include "fuzz_util.h"
#include "mbtrack/io/skin_model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = (mbtrack::fuzz::ScratchDir() / "skin.json").string();
  mbtrack::fuzz::WriteInput(path, data, size);
  mbtrack::fuzz::ExpectCleanFailure(path, [&] { mbtrack::ReadSkinModel(path); });
  return 0;
}
