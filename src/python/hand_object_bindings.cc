// read_multiview, MultiViewSequence, HandObjectTracker and HandObjectResult: the multi-view
// hand-object mode (attachment A) frame by frame, with the records `mbtrack track` writes for
// a multi-view folder (io/pose_records.h, TrackRecord).
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "arrays.h"
#include "bindings.h"
#include "mbtrack/io/multiview.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/track/hand_object_mode.h"

namespace mbtrack::python {
namespace {

using namespace pybind11::literals;

struct PyHandObjectTracker {
  std::unique_ptr<Tracker> tracker;
  const HandObjectMode* mode = nullptr;  // the tracker's
  int next_frame = 0;
};

struct PyHandObjectResult {
  TrackResult result;
  PoseRecord record;
};

// Cameras from a cameras.json path or a list of camera dicts (each like camera.json, with
// cam_from_world in mm).
std::vector<Camera> CamerasFromPython(const py::object& cameras) {
  if (py::isinstance<py::str>(cameras)) return ReadCameraRig(cameras.cast<std::string>()).cameras;
  if (!py::isinstance<py::sequence>(cameras)) {
    throw py::type_error("cameras: expected the path of a cameras.json or a list of camera dicts");
  }
  std::vector<Camera> out;
  for (const py::handle& c : cameras) out.push_back(CameraFromPython(py::reinterpret_borrow<py::object>(c)));
  if (out.empty()) throw py::value_error("cameras: the list is empty");
  return out;
}

Eigen::Isometry3d IsometryFromPython(const py::object& m, const char* name) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(m);
  if (!a || a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    throw py::value_error(std::string(name) + ": expected a 4x4 matrix");
  }
  Eigen::Isometry3d t;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) t.matrix()(r, c) = a.at(r, c);
  }
  return t;
}

py::array MatrixToArray(const Eigen::Isometry3d& t) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = t.matrix()(r, c);
  }
  return a;
}

std::vector<Image<Rgb8>> ColorsFromPython(const py::sequence& colors) {
  std::vector<Image<Rgb8>> out;
  for (const py::handle& c : colors) out.push_back(ColorFromArray(c, "colors[i]"));
  return out;
}

std::vector<Image<float>> DepthsFromPython(const py::object& depths) {
  std::vector<Image<float>> out;
  if (depths.is_none()) return out;
  for (const py::handle& d : depths.cast<py::sequence>()) out.push_back(DepthFromArray(d, "depths[i]"));
  return out;
}

PyHandObjectTracker MakeTracker(const py::object& cameras, const py::object& object, const std::string& side,
                                std::uint64_t seed, int threads, const std::string& cues, const py::object& hand_spec,
                                int reinit_after, std::optional<double> lost_skin_term,
                                std::optional<double> doubtful_skin_term, int particles, int generations) {
  std::optional<ObjectShape> shape;
  if (!object.is_none()) {
    const std::string name = object.cast<std::string>();
    if (name != "none") shape = ParseObjectShape(name);
  }
  HandObjectTrackerOptions o;
  o.seed = seed;
  o.cues = ParseHandObjectCues(cues);
  o.reinit_after = reinit_after;
  if (lost_skin_term) o.lost_skin_term = *lost_skin_term;
  // A lower lost threshold alone lowers the doubtful one with it.
  o.doubtful_skin_term = doubtful_skin_term.value_or(std::min(o.doubtful_skin_term, o.lost_skin_term));
  o.particles = particles;
  o.generations = generations;
  const HandModel hand(HandSpecFromPython(hand_spec), ParseSideName(side, "side"));
  auto mode = std::make_unique<HandObjectMode>(CamerasFromPython(cameras), hand, shape, o, DefaultSkinModel(), threads);
  const HandObjectMode* m = mode.get();
  return PyHandObjectTracker{std::make_unique<Tracker>(std::move(mode)), m};
}

PyHandObjectResult Step(PyHandObjectTracker& t, const py::sequence& colors, const py::object& depths,
                        std::optional<int> frame, bool initialize) {
  MultiViewFrame images{0, ColorsFromPython(colors), DepthsFromPython(depths)};
  if (!images.depth_mm.empty() && images.depth_mm.size() != images.color.size()) {
    throw py::value_error("depths: " + std::to_string(images.depth_mm.size()) + " images for " +
                          std::to_string(images.color.size()) + " colour images");
  }
  const MultiFrame multiframe = ToMultiFrame(std::move(images));
  const int index = frame.value_or(t.next_frame);
  PyHandObjectResult out;
  {
    py::gil_scoped_release release;
    if (initialize) t.tracker->Reset();
    out.result = t.tracker->Track(multiframe);
  }
  if (initialize && !out.result.has_pose()) {
    throw std::runtime_error("initialize: the hand's skin is visible in fewer than two views");
  }
  out.record = TrackRecord(out.result, index);
  t.next_frame = index + 1;
  return out;
}

void SetPose(PyHandObjectTracker& t, const std::vector<double>& hand, const py::object& world_from_object,
             const py::object& size_mm) {
  std::vector<double> params = hand;
  if (params.size() != static_cast<size_t>(kHandParams)) {
    throw py::value_error("hand_params: expected " + std::to_string(kHandParams) + " values, got " +
                          std::to_string(params.size()));
  }
  const bool has_object = t.mode->object_shape().has_value();
  if (has_object != !world_from_object.is_none() || has_object != !size_mm.is_none()) {
    throw py::value_error(has_object ? "set_pose: this tracker has an object: give world_from_object and size_mm"
                                     : "set_pose: this tracker has no object: give the hand's parameters only");
  }
  if (has_object) {
    const std::vector<double> size = size_mm.cast<std::vector<double>>();
    const std::vector<double> object = ObjectParams(IsometryFromPython(world_from_object, "world_from_object"), size);
    params.insert(params.end(), object.begin(), object.end());
  }
  if (params.size() != static_cast<size_t>(t.tracker->num_params())) {
    throw py::value_error("size_mm: expected " + std::to_string(t.tracker->num_params() - kHandParams - 7) +
                          " values for a " + ObjectShapeName(*t.mode->object_shape()));
  }
  for (double v : params) {
    if (!std::isfinite(v)) throw py::value_error("set_pose: the pose has a value that is not finite");
  }
  t.tracker->SetPose(params);
}

py::tuple ReadMultiFrame(const MultiViewReader& reader, py::ssize_t i) {
  if (i < 0) i += reader.num_frames();
  if (i < 0 || i >= reader.num_frames()) throw py::index_error("frame index out of range");
  MultiViewFrame frame;
  {
    py::gil_scoped_release release;
    frame = reader.Read(static_cast<int>(i));
  }
  py::list colors;
  for (Image<Rgb8>& c : frame.color) {
    const py::ssize_t h = c.height(), w = c.width();
    auto owned = std::make_unique<Image<Rgb8>>(std::move(c));
    const std::uint8_t* data = owned->row(0)->data();
    colors.append(OwningArray<std::uint8_t>({h, w, 3}, std::move(owned), data));
  }
  if (frame.depth_mm.empty()) return py::make_tuple(colors, py::none());
  py::list depths;
  for (const Image<float>& d : frame.depth_mm) {
    py::array_t<std::uint16_t> a({static_cast<py::ssize_t>(d.height()), static_cast<py::ssize_t>(d.width())});
    std::uint16_t* p = a.mutable_data();
    for (float v : d.pixels()) *p++ = static_cast<std::uint16_t>(std::lround(v));
    depths.append(a);
  }
  return py::make_tuple(colors, depths);
}

}  // namespace

void BindHandObject(py::module_& m) {
  py::class_<MultiViewReader>(
      m, "MultiViewSequence",
      "A multi-view folder (cameras.json, viewK/color/, optional viewK/depth/; "
      "docs/hand_object.md). len(seq) multiframes, numbered from 0 (the frame index of the poses "
      "files); seq[i] is (colors, depths): "
      "one np.uint8[H, W, 3] RGB image per view, and one np.uint16[H, W] depth "
      "image in mm per view or None.")
      .def_property_readonly(
          "cameras",
          [](const MultiViewReader& r) {
            py::list cams;
            for (const Camera& c : r.rig().cameras) cams.append(CameraToDict(c, 1.0));
            return cams;
          },
          "The selected views' cameras as dicts (intrinsics and cam_from_world, world frame in mm).")
      .def_property_readonly(
          "names", [](const MultiViewReader& r) { return r.rig().names; }, "The selected views' names.")
      .def_property_readonly("views", &MultiViewReader::view_indices, "Indices of the selected views in cameras.json.")
      .def_property_readonly("has_depth", &MultiViewReader::has_depth, "Whether the views have depth.")
      .def_property_readonly(
          "groundtruth_path", [](const MultiViewReader& r) { return PathOrNone(r.groundtruth_path()); },
          "The folder's groundtruth.jsonl, or None.")
      .def("__len__", &MultiViewReader::num_frames)
      .def("__getitem__", &ReadMultiFrame, "i"_a, "Multiframe i as (colors, depths); negative i counts from the end.")
      .def("__repr__", [](const MultiViewReader& r) {
        return "<mbtrack.MultiViewSequence " + std::to_string(r.num_frames()) + " frames " +
               std::to_string(r.num_views()) + " views" + (r.has_depth() ? " color+depth>" : " color>");
      });

  m.def(
      "read_multiview",
      [](const std::string& path, const std::optional<std::vector<int>>& views) {
        return MultiViewReader::Open(path, views.value_or(std::vector<int>{}));
      },
      "path"_a, "views"_a = py::none(),
      "Opens a multi-view folder; views: indices into cameras.json (None = all). Raises RuntimeError "
      "naming the file for a missing or bad cameras.json, a missing view folder or frame.");

  py::class_<PyHandObjectResult>(m, "HandObjectResult", "One multiframe's outcome of HandObjectTracker.")
      .def_property_readonly(
          "frame", [](const PyHandObjectResult& r) { return r.record.frame; }, "The frame index.")
      .def_property_readonly(
          "status", [](const PyHandObjectResult& r) { return r.record.status; },
          "'tracking', 'reinitialized' (the automatic start, or a lost fit replaced by it), 'lost' "
          "(the verdict: not to be trusted) or 'no_hand' (a start that found no hand: no pose).")
      .def_property_readonly(
          "keypoints_mm",
          [](const py::object& self) {
            const auto& r = self.cast<const PyHandObjectResult&>();
            if (!r.result.has_pose()) return py::object(py::none());
            return py::object(ViewArray<double>({kHandKeypoints, 3}, r.result.parts[0].keypoints_mm[0].data(), self));
          },
          "np.float64[21, 3]: the hand's keypoints in the world frame, mm (None without a pose).")
      .def_property_readonly(
          "params",
          [](const py::object& self) {
            const auto& r = self.cast<const PyHandObjectResult&>();
            return ViewArray<double>({static_cast<py::ssize_t>(r.result.params.size())}, r.result.params.data(), self);
          },
          "np.float64[n]: the hand's 27 parameters, then the object's (centre, quaternion w x y z, sizes).")
      .def_property_readonly(
          "object",
          [](const PyHandObjectResult& r) -> py::object {
            if (r.record.objects.empty()) return py::none();
            const ObjectPoseRecord& o = r.record.objects[0];
            return py::dict("type"_a = o.type, "world_from_object"_a = MatrixToArray(o.world_from_object),
                            "size_mm"_a = o.size_mm);
          },
          "None (hand only) or a dict: type, world_from_object (np.float64[4, 4], mm), size_mm "
          "(an ellipsoid's radii, a cuboid's edges, a cylinder's radius and height).")
      .def_property_readonly(
          "objective", [](const PyHandObjectResult& r) { return r.result.objective; }, "E of Eq. 1 (lower is better).")
      .def_property_readonly(
          "terms",
          [](const PyHandObjectResult& r) {
            const EdgeSkinTerms& e = r.result.terms;
            return py::dict("skin"_a = e.skin, "edge"_a = e.edge, "depth"_a = e.depth, "penalty"_a = e.penalty,
                            "total"_a = e.total, "skin_per_view"_a = r.result.view_skin);
          },
          "The terms of E, summed over the views: skin, edge (reference pixels), depth (mm, depth cues), "
          "the penetration W (mm, before its weight) and the total; skin_per_view: the skin term of each "
          "view (0 = model and skin coincide, 1 = no overlap).")
      .def_property_readonly("cues_ms", [](const PyHandObjectResult& r) { return r.result.observe_ms; })
      .def_property_readonly("search_ms", [](const PyHandObjectResult& r) { return r.result.search_ms; })
      .def(
          "to_json",
          [](const PyHandObjectResult& r) {
            PoseRecord record = r.record;
            record.ms.reset();
            return PoseRecordToJson(record).dump();
          },
          "The frame's line of a poses.jsonl file (without the timing field ms).")
      .def("__repr__", [](const PyHandObjectResult& r) {
        return "<mbtrack.HandObjectResult frame " + std::to_string(r.record.frame) + " " + r.record.status + ">";
      });

  py::class_<PyHandObjectTracker>(m, "HandObjectTracker",
                                  "Tracks a hand and the object it manipulates through synchronized, "
                                  "calibrated colour views (attachment A: skin and edges per view, "
                                  "interpenetration penalised, PSO 64 x 40 from the last frame), with the "
                                  "defaults of `mbtrack track` on a multi-view folder. Not thread-safe.")
      .def(py::init(&MakeTracker), "cameras"_a, "object"_a = "cuboid", "side"_a = "right", "seed"_a = 1,
           "threads"_a = 0, py::kw_only(), "cues"_a = "color", "hand_spec"_a = py::none(), "reinit_after"_a = 3,
           "lost_skin_term"_a = py::none(), "doubtful_skin_term"_a = py::none(),
           "particles"_a = HandObjectTrackerOptions{}.particles,
           "generations"_a = HandObjectTrackerOptions{}.generations,
           "cameras: MultiViewSequence.cameras, a list of camera dicts, or the path of a cameras.json; "
           "object: 'ellipsoid', 'cuboid', 'cylinder', or None (the hand alone); side: 'right' or "
           "'left'; seed: the random seed (results depend on it only, not on threads); threads: 0 = "
           "all cores; cues: 'color' (the paper), 'depth' or 'both' (views with depth); hand_spec: "
           "None, a dict like a hand-spec JSON, or its path; reinit_after: lost frames in a row before "
           "the automatic start replaces a doubtful fit that it explains better (0 = never); lost_skin_term, "
           "doubtful_skin_term: the verdict's thresholds on the mean skin term over the views (lost: reported "
           "'lost'; doubtful: compared with the automatic start; None: the defaults); particles, generations: the PSO "
           "budget per "
           "frame (`track --particles --generations`; the paper's 64 x 40 by default). Raises ValueError for a "
           "bad value.")
      .def("set_pose", &SetPose, "hand_params"_a, "world_from_object"_a = py::none(), "size_mm"_a = py::none(),
           "Sets the pose to track from: the hand's 27 parameters (a record's params) and, with an object, "
           "its world_from_object (4x4, mm) and size_mm (as in groundtruth.jsonl).")
      .def(
          "initialize",
          [](PyHandObjectTracker& t, const py::sequence& colors, const py::object& depths, std::optional<int> frame) {
            return Step(t, colors, depths, frame, true);
          },
          "colors"_a, "depths"_a = py::none(), "frame"_a = py::none(),
          "Forgets the pose and finds the hand and the object from this multiframe alone (the automatic "
          "start); returns it as a result with status 'reinitialized' (or 'lost' when the verdict "
          "rejects it). Raises RuntimeError when fewer than two views show skin.")
      .def(
          "track",
          [](PyHandObjectTracker& t, const py::sequence& colors, const py::object& depths, std::optional<int> frame) {
            return Step(t, colors, depths, frame, false);
          },
          "colors"_a, "depths"_a = py::none(), "frame"_a = py::none(),
          "Tracks one multiframe from the last pose, or without one (before set_pose, or after a "
          "start that found no hand) runs the automatic start: colors, one np.uint8[H, W, 3] RGB "
          "image per camera; depths (depth cues), one np.uint16[H, W] or np.float32[H, W] in mm per "
          "camera. frame: the index written in the result (default: the previous one + 1, from 0). "
          "Releases the GIL while it runs. Raises ValueError for a wrong count or size.")
      .def_property_readonly(
          "num_params", [](const PyHandObjectTracker& t) { return t.tracker->num_params(); },
          "27 for the hand, plus 7 and the sizes for the object.")
      .def_property_readonly("object", [](const PyHandObjectTracker& t) -> py::object {
        if (!t.mode->object_shape()) return py::none();
        return py::str(ObjectShapeName(*t.mode->object_shape()));
      });
}

}  // namespace mbtrack::python
