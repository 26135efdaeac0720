// Fuzzes hand spec files (--hand-spec): ReadJsonFile + ParseHandSpec, then builds the model as
// the commands do (HandModel validates the spec).
#include "fuzz_util.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/model/hand_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string path = (mbtrack::fuzz::ScratchDir() / "hand_spec.json").string();
  mbtrack::fuzz::WriteInput(path, data, size);
  mbtrack::fuzz::ExpectCleanFailure(path, [&] {
    const mbtrack::HandSpec spec = mbtrack::ParseHandSpec(mbtrack::ReadJsonFile(path), path);
    // The spec's own validation message does not know the file; the commands prefix it.
    try {
      const mbtrack::HandModel model(spec);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(path + ": " + e.what());
    }
  });
  return 0;
}
