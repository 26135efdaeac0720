// render: a hand pose rendered by the fast renderer at a camera's full size.
#include <pybind11/stl.h>

#include <memory>

#include "arrays.h"
#include "bindings.h"
#include "mbtrack/io/json_io.h"
#include "mbtrack/model/hand_model.h"
#include "mbtrack/render/tile_renderer.h"

namespace mbtrack::python {
namespace {

using namespace pybind11::literals;

py::tuple Render(const std::vector<double>& params, const py::object& camera, const std::string& side,
                 const py::object& hand_spec) {
  // The pose file's checks and messages (27 finite numbers, a known side).
  const HandPoseFile pose = ParseHandPose(nlohmann::json{{"params", params}, {"side", side}}, "pose");
  const Camera cam = CameraFromPython(camera);
  const HandDecoder decoder{HandModel(HandSpecFromPython(hand_spec), pose.side)};
  auto images = std::make_unique<RenderedImages>();
  {
    py::gil_scoped_release release;
    std::vector<Primitive> prims(decoder.num_primitives());
    decoder.Decode(pose.params, prims);
    *images = RenderImages(prims, cam);
  }
  const py::ssize_t h = cam.intrinsics.height, w = cam.intrinsics.width;
  const float* depth_data = images->depth_mm.row(0);
  const std::uint8_t* label_data = images->labels.row(0);
  // Both arrays share the one rendering: the labels' array keeps it alive for the depth's.
  py::array labels = OwningArray<std::uint8_t>({h, w}, std::move(images), label_data);
  return py::make_tuple(ViewArray<float>({h, w}, depth_data, labels), labels);
}

}  // namespace

void BindRender(py::module_& m) {
  m.def("render", &Render, "params"_a, "camera"_a, "side"_a = "right", "hand_spec"_a = py::none(),
        "Renders a hand pose (27 parameters: README, the hand model) with a camera (a dict like "
        "camera.json or its path): returns (depth np.float32[H, W] in mm, 0 = background; labels "
        "np.uint8[H, W], 0 = background, else the part, HandPrimitiveName). Same renderer and "
        "checks as `mbtrack render`; raises ValueError for a bad pose or camera.");
}

}  // namespace mbtrack::python
