#include "mbtrack/eval/object_evaluation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mbtrack {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool SameSize(double a, double b) { return std::abs(a - b) <= std::max(0.01 * std::max(a, b), 0.5); }

// Angle (radians) of the rotation a^T b.
double RotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = 0.5 * ((a.transpose() * b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// Sign-free angle (radians) between two unit axes.
double AxisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.dot(b)), 0.0, 1.0));
}

// A signed axis permutation: truth axis j corresponds to estimate axis axis[j] times sign[j].
struct SignedPermutation {
  std::array<int, 3> axis;
  std::array<int, 3> sign;
  Eigen::Matrix3d Matrix() const {  // P with R_estimate * P in the truth's labelling
    Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
    for (int j = 0; j < 3; ++j) p(axis[j], j) = sign[j];
    return p;
  }
};

// The 24 proper signed permutations of three axes.
const std::vector<SignedPermutation>& ProperPermutations() {
  static const std::vector<SignedPermutation> all = [] {
    std::vector<SignedPermutation> out;
    std::array<int, 3> axis = {0, 1, 2};
    do {
      for (int s = 0; s < 8; ++s) {
        SignedPermutation p{axis, {s & 1 ? -1 : 1, s & 2 ? -1 : 1, s & 4 ? -1 : 1}};
        if (p.Matrix().determinant() > 0) out.push_back(p);
      }
    } while (std::next_permutation(axis.begin(), axis.end()));
    return out;
  }();
  return all;
}

// Axis indices sorted by size, ascending (stable: ties keep the axis order).
std::array<int, 3> RankOrder(const std::vector<double>& size) {
  std::array<int, 3> order = {0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] < size[b]; });
  return order;
}

ObjectError CompareTriaxial(const ObjectPoseRecord& estimate, const ObjectPoseRecord& truth, bool ellipsoid) {
  ObjectError e;
  e.type_matches = true;
  e.position_mm = (estimate.world_from_object.translation() - truth.world_from_object.translation()).norm();
  const Eigen::Matrix3d rt = truth.world_from_object.rotation();
  const Eigen::Matrix3d re = estimate.world_from_object.rotation();
  const std::vector<double>& ts = truth.size_mm;
  const std::vector<double>& es = estimate.size_mm;
  // Size classes of the truth over its rank positions: class_of_rank[k] for the k-th smallest.
  const std::array<int, 3> truth_rank = RankOrder(ts), est_rank = RankOrder(es);
  std::array<int, 3> class_of_rank = {0, 0, 0};
  for (int k = 1; k < 3; ++k) {
    class_of_rank[k] = class_of_rank[k - 1] + (SameSize(ts[truth_rank[k - 1]], ts[truth_rank[k]]) ? 0 : 1);
  }
  const int classes = class_of_rank[2] + 1;
  std::array<int, 3> truth_class{}, est_class{};  // per axis
  for (int k = 0; k < 3; ++k) {
    truth_class[truth_rank[k]] = class_of_rank[k];
    est_class[est_rank[k]] = class_of_rank[k];
  }
  // The rank matching: truth axis of rank k <-> estimate axis of rank k (minimises the L1 size
  // difference within each class).
  std::array<int, 3> rank_match{};
  for (int k = 0; k < 3; ++k) rank_match[truth_rank[k]] = est_rank[k];
  auto size_error = [&](const std::array<int, 3>& axis) {
    double sum = 0;
    for (int j = 0; j < 3; ++j) sum += std::abs(es[axis[j]] - ts[j]);
    return sum / 3;
  };
  auto set_sizes = [&](const std::array<int, 3>& axis) {
    e.size_mm = size_error(axis);
    e.estimated_size_mm.assign(3, 0.0);
    for (int j = 0; j < 3; ++j) e.estimated_size_mm[j] = es[axis[j]];
  };

  if (ellipsoid && classes == 1) {  // sphere: every rotation is a symmetry
    e.orientation_deg = 0;
    set_sizes(rank_match);
    return e;
  }
  if (ellipsoid && classes == 2) {  // spheroid: only the distinct axis has a direction
    int distinct = 0;
    for (int j = 0; j < 3; ++j) {
      int same = 0;
      for (int i = 0; i < 3; ++i) same += truth_class[i] == truth_class[j];
      if (same == 1) distinct = j;
    }
    e.orientation_deg = kRadToDeg * AxisAngle(rt.col(distinct), re.col(rank_match[distinct]));
    set_sizes(rank_match);
    return e;
  }
  // Discrete symmetries: the best allowed permutation; ties go to the smaller size error.
  double best_angle = std::numeric_limits<double>::infinity(), best_size = best_angle;
  std::array<int, 3> best_axis = rank_match;
  for (const SignedPermutation& p : ProperPermutations()) {
    bool allowed = true;
    for (int j = 0; j < 3; ++j) allowed = allowed && est_class[p.axis[j]] == truth_class[j];
    if (!allowed) continue;
    const double angle = RotationAngle(rt, re * p.Matrix());
    const double size = size_error(p.axis);
    if (angle < best_angle - 1e-9 || (angle < best_angle + 1e-9 && size < best_size)) {
      best_angle = std::min(angle, best_angle);
      best_size = size;
      best_axis = p.axis;
    }
  }
  e.orientation_deg = kRadToDeg * best_angle;
  set_sizes(best_axis);
  return e;
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string Sizes(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Number(v[i]);
  return s + "]";
}

}  // namespace

ObjectError CompareObject(const ObjectPoseRecord& estimate, const ObjectPoseRecord& truth) {
  ObjectError e;
  if (estimate.type != truth.type) {
    e.type_matches = false;
    e.position_mm = e.orientation_deg = e.size_mm = kNan;
    return e;
  }
  const std::string& type = truth.type;
  const size_t want = type == "cylinder" ? 2 : 3;
  const bool known = type == "ellipsoid" || type == "cuboid" || type == "cylinder";
  if (known) {
    for (const ObjectPoseRecord* o : {&estimate, &truth}) {
      if (o->size_mm.size() != want) {
        throw std::invalid_argument("object \"" + o->name + "\" (" + type + ") has " +
                                    std::to_string(o->size_mm.size()) + " sizes, wanted " + std::to_string(want));
      }
    }
  }
  if (type == "ellipsoid" || type == "cuboid") return CompareTriaxial(estimate, truth, type == "ellipsoid");
  e.type_matches = true;
  e.position_mm = (estimate.world_from_object.translation() - truth.world_from_object.translation()).norm();
  if (type == "cylinder") {
    e.orientation_deg =
        kRadToDeg * AxisAngle(truth.world_from_object.rotation().col(2), estimate.world_from_object.rotation().col(2));
    e.size_mm =
        0.5 * (std::abs(estimate.size_mm[0] - truth.size_mm[0]) + std::abs(estimate.size_mm[1] - truth.size_mm[1]));
    e.estimated_size_mm = estimate.size_mm;
  } else {
    e.orientation_deg = e.size_mm = kNan;
  }
  return e;
}

ObjectEvaluationSummary EvaluateObjects(const std::vector<PoseRecord>& estimates,
                                        const std::vector<PoseRecord>& groundtruth) {
  ObjectEvaluationSummary s;
  std::map<int, const PoseRecord*> by_frame;
  for (const PoseRecord& e : estimates) by_frame[e.frame] = &e;
  struct Sums {
    double position = 0, orientation = 0, size = 0;
    int orientation_n = 0, size_n = 0;
    std::vector<double> est_size, true_size;
  };
  std::vector<Sums> sums;
  Sums total;
  for (const PoseRecord& truth : groundtruth) {
    if (truth.objects.empty()) continue;
    ++s.frames;
    if (s.objects.size() < truth.objects.size()) {
      s.objects.resize(truth.objects.size());
      sums.resize(truth.objects.size());
    }
    const auto it = by_frame.find(truth.frame);
    const bool failed = it == by_frame.end() || !it->second->tracked();
    for (size_t i = 0; i < truth.objects.size(); ++i) {
      ObjectSlotEvaluation& slot = s.objects[i];
      if (slot.frames++ == 0) {
        slot.name = truth.objects[i].name;
        slot.truth_type = truth.objects[i].type;
      }
    }
    if (failed) {
      ++s.frames_failed;
      continue;
    }
    const PoseRecord& estimate = *it->second;
    for (size_t i = 0; i < truth.objects.size() && i < estimate.objects.size(); ++i) {
      ObjectSlotEvaluation& slot = s.objects[i];
      ++slot.compared;
      ++s.compared;
      ++slot.estimated_type_counts[estimate.objects[i].type];
      const ObjectError e = CompareObject(estimate.objects[i], truth.objects[i]);
      if (!e.type_matches) continue;
      ++slot.type_matches;
      ++s.type_matches;
      slot.worst_position_mm = std::max(slot.worst_position_mm, e.position_mm);
      Sums& sum = sums[i];
      for (Sums* x : {&sum, &total}) {
        x->position += e.position_mm;
        if (std::isfinite(e.orientation_deg)) {
          x->orientation += e.orientation_deg;
          ++x->orientation_n;
        }
        if (std::isfinite(e.size_mm)) {
          x->size += e.size_mm;
          ++x->size_n;
        }
      }
      const std::vector<double>& ts = truth.objects[i].size_mm;
      if (!e.estimated_size_mm.empty() && e.estimated_size_mm.size() == ts.size()) {
        if (sum.est_size.empty()) {
          sum.est_size.assign(ts.size(), 0.0);
          sum.true_size.assign(ts.size(), 0.0);
        }
        if (sum.est_size.size() == ts.size()) {
          for (size_t k = 0; k < ts.size(); ++k) {
            sum.est_size[k] += e.estimated_size_mm[k];
            sum.true_size[k] += ts[k];
          }
        }
      }
    }
  }
  if (s.frames == 0) throw std::invalid_argument("the ground truth has no frame with an object");
  auto mean = [](double sum, int n) { return n > 0 ? sum / n : kNan; };
  for (size_t i = 0; i < s.objects.size(); ++i) {
    ObjectSlotEvaluation& slot = s.objects[i];
    const Sums& sum = sums[i];
    slot.position_mean_mm = mean(sum.position, slot.type_matches);
    slot.orientation_mean_deg = mean(sum.orientation, sum.orientation_n);
    slot.size_mean_mm = mean(sum.size, sum.size_n);
    for (size_t k = 0; k < sum.est_size.size(); ++k) {
      slot.mean_estimated_size_mm.push_back(mean(sum.est_size[k], sum.size_n));
      slot.mean_true_size_mm.push_back(mean(sum.true_size[k], sum.size_n));
    }
    s.worst_position_mm = std::max(s.worst_position_mm, slot.worst_position_mm);
  }
  s.position_mean_mm = mean(total.position, s.type_matches);
  s.orientation_mean_deg = mean(total.orientation, total.orientation_n);
  s.size_mean_mm = mean(total.size, total.size_n);
  if (!s.objects.empty()) {
    s.mean_estimated_size_mm = s.objects[0].mean_estimated_size_mm;
    s.mean_true_size_mm = s.objects[0].mean_true_size_mm;
  }
  return s;
}

std::string ObjectEvaluationSummary::Report() const {
  std::ostringstream o;
  o << "object_groundtruth_frames: " << frames << "\n";
  o << "object_frames_failed: " << frames_failed << " (missing from the estimates or a status other than a pose)\n";
  o << "object_comparisons: " << compared << "\n";
  o << "object_type_matches: " << type_matches << " of " << compared << "\n";
  for (size_t i = 0; i < objects.size(); ++i) {
    const ObjectSlotEvaluation& s = objects[i];
    const std::string p = "object" + std::to_string(i) + "_";
    o << p << "name: " << (s.name.empty() ? "-" : s.name) << "\n";
    o << p << "true_type: " << s.truth_type << "\n";
    o << p << "estimated_types:";
    if (s.estimated_type_counts.empty()) o << " none";
    for (const auto& [type, n] : s.estimated_type_counts) o << " " << type << "=" << n;
    o << "\n";
    o << p << "type_accuracy_pct: " << Number(s.compared > 0 ? 100.0 * s.type_matches / s.compared : kNan) << "\n";
    o << p << "mean_estimated_size_mm: " << Sizes(s.mean_estimated_size_mm) << "\n";
    o << p << "mean_true_size_mm: " << Sizes(s.mean_true_size_mm) << "\n";
    o << p << "position_error_mm: " << Number(s.position_mean_mm) << "\n";
    o << p << "orientation_error_deg: " << Number(s.orientation_mean_deg) << "\n";
    o << p << "size_error_mm: " << Number(s.size_mean_mm) << "\n";
  }
  o << "object_worst_position_error_mm: " << Number(worst_position_mm) << "\n";
  o << "object_position_error_mm: " << Number(position_mean_mm) << "\n";
  o << "object_orientation_error_deg: " << Number(orientation_mean_deg) << "\n";
  o << "object_size_error_mm: " << Number(size_mean_mm);
  return o.str();
}

}  // namespace mbtrack
