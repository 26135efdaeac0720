#include "arrays.h"

#include <cstring>

#include "mbtrack/io/json_io.h"

namespace mbtrack::python {

using namespace pybind11::literals;

namespace {

// The array behind `handle` with `ndim` dimensions, C-contiguous; Python's error types for a
// wrong kind of object, dimension count or layout.
py::array CheckedArray(const py::handle& handle, const char* name, int ndim, const char* expected) {
  if (!py::isinstance<py::array>(handle)) {
    throw py::type_error(std::string(name) + " must be a numpy array (" + expected + "), got " +
                         std::string(py::str(py::type::of(handle).attr("__name__"))));
  }
  py::array a = py::reinterpret_borrow<py::array>(handle);
  if (a.ndim() != ndim) {
    throw py::value_error(std::string(name) + " must have shape " + expected + ", got " +
                          std::string(py::str(a.attr("shape"))));
  }
  // A C-contiguous layout is what the images are; a strided view (a crop, a channel slice) would
  // need a hidden copy, so the caller makes it with np.ascontiguousarray.
  if (!(a.flags() & py::array::c_style)) {
    throw py::value_error(std::string(name) + " must be C-contiguous (use np.ascontiguousarray), got strides " +
                          std::string(py::str(a.attr("strides"))));
  }
  return a;
}

std::string DtypeName(const py::array& a) { return py::str(a.dtype()); }

}  // namespace

Image<float> DepthFromArray(const py::handle& handle, const char* name) {
  const py::array a = CheckedArray(handle, name, 2, "(H, W) of uint16 or float32 mm");
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  Image<float> depth(w, h);
  if (a.dtype().is(py::dtype::of<std::uint16_t>())) {
    const auto* src = static_cast<const std::uint16_t*>(a.data());
    float* dst = depth.row(0);
    for (std::size_t i = 0, n = static_cast<std::size_t>(w) * h; i < n; ++i) dst[i] = src[i];
  } else if (a.dtype().is(py::dtype::of<float>())) {
    std::memcpy(depth.row(0), a.data(), sizeof(float) * static_cast<std::size_t>(w) * h);
  } else {
    throw py::type_error(std::string(name) + " must be uint16 or float32 (mm), got " + DtypeName(a));
  }
  return depth;
}

Image<Rgb8> ColorFromArray(const py::handle& handle, const char* name) {
  const py::array a = CheckedArray(handle, name, 3, "(H, W, 3) of uint8 RGB");
  if (a.shape(2) != 3) {
    throw py::value_error(std::string(name) + " must have shape (H, W, 3) of uint8 RGB, got " +
                          std::string(py::str(a.attr("shape"))));
  }
  if (!a.dtype().is(py::dtype::of<std::uint8_t>())) {
    throw py::type_error(std::string(name) + " must be uint8 RGB, got " + DtypeName(a));
  }
  Image<Rgb8> rgb(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
  std::memcpy(rgb.row(0), a.data(), static_cast<std::size_t>(a.nbytes()));
  return rgb;
}

nlohmann::json ToJson(const py::handle& object) {
  const std::string text = py::module_::import("json").attr("dumps")(object).cast<std::string>();
  return nlohmann::json::parse(text);
}

py::object FromJson(const nlohmann::json& json) { return py::module_::import("json").attr("loads")(json.dump()); }

Camera CameraFromPython(const py::object& camera) {
  if (py::isinstance<py::str>(camera)) {
    const std::string path = camera.cast<std::string>();
    return ParseCamera(ReadJsonFile(path), path);
  }
  if (!py::isinstance<py::dict>(camera)) {
    throw py::type_error("camera must be a dict like camera.json or its path");
  }
  return ParseCamera(ToJson(camera), "camera");
}

py::dict CameraToDict(const Camera& camera, double depth_scale_mm) {
  const Intrinsics& k = camera.intrinsics;
  py::dict d("width"_a = k.width, "height"_a = k.height, "fx"_a = k.fx, "fy"_a = k.fy, "cx"_a = k.cx, "cy"_a = k.cy,
             "depth_scale_mm"_a = depth_scale_mm);
  if (!camera.cam_from_world.matrix().isIdentity(0)) {
    py::list rows;
    for (int r = 0; r < 4; ++r) {
      py::list row;
      for (int c = 0; c < 4; ++c) row.append(camera.cam_from_world.matrix()(r, c));
      rows.append(row);
    }
    d["cam_from_world"] = rows;
  }
  return d;
}

py::object PathOrNone(const std::string& path) {
  if (path.empty()) return py::none();
  return py::str(path);
}

HandSpec HandSpecFromPython(const py::object& spec) {
  if (spec.is_none()) return HandSpec::Default();
  if (py::isinstance<py::str>(spec)) {
    const std::string path = spec.cast<std::string>();
    return ParseHandSpec(ReadJsonFile(path), path);
  }
  if (!py::isinstance<py::dict>(spec)) throw py::type_error("hand_spec must be None, a dict or a path");
  return ParseHandSpec(ToJson(spec), "hand_spec");
}

}  // namespace mbtrack::python
