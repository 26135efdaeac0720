// HandTracker, TrackResult and Hand: FrameTracker (io/frame_tracker.h) with the command line's
// defaults, so a Python loop gives the poses `mbtrack track --init auto` writes.
#include <pybind11/stl.h>

#include <optional>

#include "arrays.h"
#include "bindings.h"
#include "mbtrack/io/frame_tracker.h"

namespace mbtrack::python {
namespace {

using namespace pybind11::literals;

struct PyHandTracker {
  FrameTracker tracker;
  int hands = 1;
  int next_frame = 0;
};

// One hand of a result; its arrays are views into the result, which `owner` keeps alive.
struct PyHand {
  py::object owner;
  const HandPoseRecord* record = nullptr;
  std::string status;
};

PyHandTracker MakeTracker(const py::object& camera, int hands, const std::string& side, std::uint64_t seed, int threads,
                          const std::string& view, const py::object& hand_spec, bool depth_only) {
  FrameTrackerOptions o;
  o.hands = hands;
  o.side = side;
  o.view = view;
  o.tracker = DefaultTrackerOptions(hands == 2 ? 2 : 1);
  o.tracker.seed = seed;
  o.threads = threads;
  o.spec = HandSpecFromPython(hand_spec);
  o.depth_only = depth_only;
  return PyHandTracker{FrameTracker(CameraFromPython(camera), o), hands};
}

FrameOutcome Track(PyHandTracker& t, const py::object& depth, const py::object& color, std::optional<int> frame) {
  Image<float> depth_mm = DepthFromArray(depth, "depth");
  const Image<Rgb8> rgb = color.is_none() ? Image<Rgb8>() : ColorFromArray(color, "color");
  const int index = frame.value_or(t.next_frame);
  FrameOutcome out;
  {
    py::gil_scoped_release release;
    out = t.tracker.Track(index, std::move(depth_mm), rgb);
  }
  t.next_frame = index + 1;
  return out;
}

py::object Keypoints(const py::object& self) {
  const auto& r = self.cast<const FrameOutcome&>();
  if (r.record.hands.empty()) return py::none();
  return ViewArray<double>({static_cast<py::ssize_t>(r.keypoints.size()), 3}, r.keypoints.front().data(), self);
}

py::list Hands(const py::object& self) {
  const auto& r = self.cast<const FrameOutcome&>();
  py::list hands;
  for (const HandPoseRecord& h : r.record.hands) {
    hands.append(PyHand{self, &h, h.status.empty() ? r.record.status : h.status});
  }
  return hands;
}

}  // namespace

void BindTracker(py::module_& m) {
  py::class_<PyHand>(m, "Hand", "One hand's pose in a frame (a view into its TrackResult).")
      .def_property_readonly(
          "side", [](const PyHand& h) { return std::string(SideName(h.record->side)); }, "'left' or 'right'.")
      .def_property_readonly(
          "status", [](const PyHand& h) { return h.status; },
          "'tracking', 'reinitialized' or 'lost' (a pose not to be trusted).")
      .def_property_readonly(
          "keypoints_mm",
          [](const PyHand& h) {
            return ViewArray<double>({kHandKeypoints, 3}, h.record->keypoints_mm[0].data(), h.owner);
          },
          "np.float64[21, 3]: the 21 keypoints in the camera frame, mm (README: the hand model).")
      .def_property_readonly(
          "params",
          [](const PyHand& h) {
            return ViewArray<double>({static_cast<py::ssize_t>(h.record->params.size())}, h.record->params.data(),
                                     h.owner);
          },
          "np.float64[27]: the pose parameters (mm, quaternion w x y z, radians).")
      .def_property_readonly(
          "fit",
          [](const PyHand& h) {
            return py::dict("explained"_a = h.record->fit_explained.value_or(0),
                            "confirmed"_a = h.record->fit_confirmed.value_or(0),
                            "unexplained_core"_a = h.record->fit_unexplained_core.value_or(0));
          },
          "The verdict's inputs: shares of the observed pixels explained, of the rendered pixels "
          "confirmed, and left unexplained as a core.")
      .def("__repr__", [](const PyHand& h) {
        return "<mbtrack.Hand " + std::string(SideName(h.record->side)) + " " + h.status + ">";
      });

  py::class_<FrameOutcome>(m, "TrackResult", "One frame's outcome of HandTracker.track.")
      .def_property_readonly(
          "frame", [](const FrameOutcome& r) { return r.record.frame; }, "The frame index.")
      .def_property_readonly(
          "status", [](const FrameOutcome& r) { return r.record.status; },
          "'tracking', 'reinitialized', 'lost', 'no_hand' or 'no_depth'.")
      .def_property_readonly(
          "has_pose", [](const FrameOutcome& r) { return !r.record.hands.empty(); },
          "Whether any hand has a pose (a lost one included).")
      .def_property_readonly(
          "objective", [](const FrameOutcome& r) { return r.objective; }, "E of the search (lower is better).")
      .def_property_readonly("keypoints_mm", &Keypoints,
                             "np.float64[21 * n, 3]: the keypoints of the n hands with a pose "
                             "(left first), camera frame, mm; None without a pose.")
      .def_property_readonly("hands", &Hands, "The hands with a pose (list of Hand, left first).")
      .def_property_readonly("skin_ms", [](const FrameOutcome& r) { return r.skin_ms; })
      .def_property_readonly("segmentation_ms", [](const FrameOutcome& r) { return r.segmentation_ms; })
      .def_property_readonly("search_ms", [](const FrameOutcome& r) { return r.search_ms; })
      .def(
          "to_json", [](const FrameOutcome& r) { return PoseRecordToJson(r.record).dump(); },
          "The frame's line of a poses.jsonl file (without the timing field ms).")
      .def("__repr__", [](const FrameOutcome& r) {
        return "<mbtrack.TrackResult frame " + std::to_string(r.record.frame) + " " + r.record.status + ">";
      });

  py::class_<PyHandTracker>(m, "HandTracker",
                            "Tracks one hand (or two interacting hands) through consecutive frames with "
                            "the defaults of `mbtrack track --init auto`: an automatic start, "
                            "re-initialization of a doubtful fit, the verdict every frame. Not "
                            "thread-safe: use one tracker per thread.")
      .def(py::init(&MakeTracker), "camera"_a, "hands"_a = 1, "side"_a = "right", "seed"_a = 1, "threads"_a = 0,
           py::kw_only(), "view"_a = "facing", "hand_spec"_a = py::none(), "depth_only"_a = false,
           "camera: a dict like camera.json (e.g. Sequence.camera) or its path; hands: 1 or 2; side: "
           "'right', 'left' or 'auto' (one hand); seed: the random seed (results depend on it only, "
           "not on threads); threads: 0 = all cores; view: two hands' convention, 'facing' or "
           "'egocentric'; hand_spec: None, a dict like a hand-spec JSON, or its path; depth_only: "
           "ignore colour. Raises ValueError with the command line's message for a bad value.")
      .def("track", &Track, "depth"_a, "color"_a = py::none(), "frame"_a = py::none(),
           "Tracks one frame: depth np.uint16[H, W] or np.float32[H, W] in mm (0 = none), color "
           "np.uint8[H, W, 3] RGB registered to depth, or None (depth only). frame: the index "
           "written in the result (default: the previous one + 1, from 0). Releases the GIL while "
           "it runs. Raises TypeError for a wrong dtype, ValueError for a wrong shape or "
           "non-contiguous array.")
      .def(
          "set_pose", [](PyHandTracker& t, const std::vector<double>& params) { t.tracker.SetPose(params); },
          "params"_a, "Sets the pose to track from (27 parameters, or 54 for two hands: left, right).")
      .def_property_readonly("hands", [](const PyHandTracker& t) { return t.hands; });
}

}  // namespace mbtrack::python
