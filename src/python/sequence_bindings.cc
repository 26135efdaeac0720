// read_sequence and Sequence: a sequence folder's frames as numpy arrays.
#include <cmath>
#include <memory>

#include "arrays.h"
#include "bindings.h"
#include "mbtrack/io/sequence.h"

namespace mbtrack::python {
namespace {

using namespace pybind11::literals;

// Frame i as (depth uint16 mm, colour uint8 RGB or None); the colour image's storage becomes
// the array's.
py::tuple ReadFrame(const SequenceReader& reader, py::ssize_t i) {
  if (i < 0) i += reader.num_frames();
  if (i < 0 || i >= reader.num_frames()) throw py::index_error("frame index out of range");
  SequenceFrame frame;
  {
    py::gil_scoped_release release;
    frame = reader.Read(static_cast<int>(i));
  }
  const py::ssize_t h = frame.depth_mm.height(), w = frame.depth_mm.width();
  py::array_t<std::uint16_t> depth({h, w});
  std::uint16_t* d = depth.mutable_data();
  for (float v : frame.depth_mm.pixels()) *d++ = static_cast<std::uint16_t>(std::lround(v));
  if (frame.rgb.empty()) return py::make_tuple(depth, py::none());
  auto rgb = std::make_unique<Image<Rgb8>>(std::move(frame.rgb));
  const std::uint8_t* data = rgb->row(0)->data();
  return py::make_tuple(depth, OwningArray<std::uint8_t>({h, w, 3}, std::move(rgb), data));
}

}  // namespace

void BindSequence(py::module_& m) {
  py::class_<SequenceReader>(m, "Sequence",
                             "An RGB-D sequence folder (docs/data.md). len(seq) frames; seq[i] is "
                             "(depth, color): depth np.uint16[H, W] in mm (0 = none), color "
                             "np.uint8[H, W, 3] RGB or None.")
      .def_property_readonly(
          "camera", [](const SequenceReader& r) { return CameraToDict(r.camera(), r.depth_scale_mm()); },
          "The camera as a dict like camera.json (width, height, fx, fy, cx, cy, depth_scale_mm).")
      .def_property_readonly("has_color", &SequenceReader::has_color, "Whether frames have colour.")
      .def_property_readonly("first_index", &SequenceReader::first_index,
                             "File number of frame 0 (the frame index of the poses files).")
      .def_property_readonly(
          "groundtruth_path", [](const SequenceReader& r) { return PathOrNone(r.groundtruth_path()); },
          "The folder's groundtruth.jsonl, or None.")
      .def("__len__", &SequenceReader::num_frames)
      .def("__getitem__", &ReadFrame, "i"_a, "Frame i as (depth, color); negative i counts from the end.")
      .def("__repr__", [](const SequenceReader& r) {
        return "<mbtrack.Sequence " + std::to_string(r.num_frames()) + " frames " +
               std::to_string(r.camera().intrinsics.width) + "x" + std::to_string(r.camera().intrinsics.height) +
               (r.has_color() ? " depth+color>" : " depth>");
      });

  m.def(
      "read_sequence",
      [](const std::string& path, const std::string& format) {
        return SequenceReader::Open(path, ParseSequenceFormat(format));
      },
      "path"_a, "format"_a = "mbtrack",
      "Opens a sequence folder (format 'mbtrack' or 'nyu'). Raises RuntimeError naming the file for "
      "a missing folder, camera.json or frame, ValueError for an unknown format.");
}

}  // namespace mbtrack::python
