// Fuzzes NYU depth frames (8-bit RGB PNG, mm = G * 256 + B) read through SequenceReader.
#include "fuzz_util.h"
#include "mbtrack/io/sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  namespace fz = mbtrack::fuzz;
  const std::filesystem::path dir = fz::ScratchDir() / "nyu";
  const std::string path = (dir / "depth_1_0000001.png").string();
  fz::WriteInput(path, data, size);
  fz::ExpectCleanFailure(path,
                         [&] { mbtrack::SequenceReader::Open(dir.string(), mbtrack::SequenceFormat::kNyu).Read(0); });
  return 0;
}
