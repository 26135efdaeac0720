// Fuzzes colour and mask PNGs: ReadRgbPng, ReadMaskPng, and a colour frame of a sequence
// (4x3 camera, valid depth).
#include "fuzz_util.h"
#include "mbtrack/io/sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  namespace fz = mbtrack::fuzz;
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fz::ScratchDir() / "seq_color";
    std::filesystem::create_directories(d / "depth");
    std::filesystem::create_directories(d / "color");
    std::ofstream(d / "camera.json") << R"({"width": 4, "height": 3, "fx": 4, "fy": 4, "cx": 2, "cy": 1.5})";
    mbtrack::SequenceFrame f;
    f.depth_mm = mbtrack::Image<float>(4, 3, 500.0f);
    mbtrack::WriteSequenceFrame(d.string(), f);
    return d;
  }();
  const std::string path = (dir / "color" / "000000.png").string();
  fz::WriteInput(path, data, size);
  fz::ExpectCleanFailure(path, [&] { mbtrack::ReadRgbPng(path); });
  fz::ExpectCleanFailure(path, [&] { mbtrack::ReadMaskPng(path); });
  fz::ExpectCleanFailure(
      path, [&] { mbtrack::SequenceReader::Open(dir.string(), mbtrack::SequenceFormat::kMbtrack).Read(0); });
  return 0;
}
