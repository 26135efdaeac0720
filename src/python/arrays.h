// Conversions between numpy arrays, Python objects and mbtrack's types for the bindings: input
// arrays are checked (dtype, shape, strides) with errors that say what was expected; outputs
// wrap C++ storage without copying it.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/model/hand_spec.h"
#include "mbtrack/observe/skin_model.h"

namespace mbtrack::python {

namespace py = pybind11;

/// A depth image in mm from an (H, W) C-contiguous array of uint16 (mm) or float32 (mm).
/// Raises TypeError for another dtype, ValueError for another shape or non-contiguous strides.
Image<float> DepthFromArray(const py::handle& array, const char* name);
/// A colour image from an (H, W, 3) C-contiguous uint8 RGB array (errors as DepthFromArray).
Image<Rgb8> ColorFromArray(const py::handle& array, const char* name);

/// A read-only numpy array over `data` (row-major `shape`) that keeps `owner` alive instead of
/// copying.
template <typename T>
py::array ViewArray(std::vector<py::ssize_t> shape, const T* data, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), {}, data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// A numpy array over `data`, which lies in `storage`: the array takes the storage over.
template <typename T, typename Storage>
py::array OwningArray(std::vector<py::ssize_t> shape, std::unique_ptr<Storage> storage, const T* data) {
  py::capsule owner(storage.release(), [](void* p) { delete static_cast<Storage*>(p); });
  return py::array(py::dtype::of<T>(), std::move(shape), {}, data, owner);
}

/// Python objects (dict, list, numbers, str) as JSON and back, through Python's json module.
nlohmann::json ToJson(const py::handle& object);
py::object FromJson(const nlohmann::json& json);

/// A camera from a dict like camera.json or the path of such a file (the command line's
/// checks and messages).
Camera CameraFromPython(const py::object& camera);
/// camera.json's dict of a camera (cam_from_world only when it is not the identity).
py::dict CameraToDict(const Camera& camera, double depth_scale_mm);
/// A path as str, or None when it is empty (an optional file of a folder).
py::object PathOrNone(const std::string& path);
/// A hand spec from None (the default), a dict like a hand-spec JSON, or its path.
HandSpec HandSpecFromPython(const py::object& spec);

}  // namespace mbtrack::python
