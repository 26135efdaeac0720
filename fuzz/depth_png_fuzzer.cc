// Fuzzes depth PNGs: ReadDepthPng (mbtrack render/compare inputs) and a sequence frame read
// through SequenceReader (16-bit depth of a 4x3 camera).
#include "fuzz_util.h"
#include "mbtrack/io/image_io.h"
#include "mbtrack/io/sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  namespace fz = mbtrack::fuzz;
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fz::ScratchDir() / "seq_depth";
    std::filesystem::create_directories(d / "depth");
    std::ofstream(d / "camera.json") << R"({"width": 4, "height": 3, "fx": 4, "fy": 4, "cx": 2, "cy": 1.5})";
    return d;
  }();
  const std::string path = (dir / "depth" / "000000.png").string();
  fz::WriteInput(path, data, size);
  fz::ExpectCleanFailure(path, [&] { mbtrack::ReadDepthPng(path, 1.0); });
  fz::ExpectCleanFailure(
      path, [&] { mbtrack::SequenceReader::Open(dir.string(), mbtrack::SequenceFormat::kMbtrack).Read(0); });
  return 0;
}
