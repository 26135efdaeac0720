#include "mbtrack/model/keypoint_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mbtrack {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Local coordinates of a step: position (3), world-frame rotation increment (3), angles (20).
constexpr int kDims = 26;
constexpr int kAngles = kHandParams - 7;
constexpr int kResiduals = 3 * kHandKeypoints;
constexpr int kFirstComparable = 2;
// The palm keypoints that no angle moves: wrist and the finger MCPs.
constexpr std::array<int, 5> kPalmKeypoints = {0, 5, 9, 13, 17};

using Params = std::array<double, kHandParams>;
using Keypoints = std::array<Eigen::Vector3d, kHandKeypoints>;
using Residuals = Eigen::Matrix<double, kResiduals, 1>;
using Jacobian = Eigen::Matrix<double, kResiduals, kDims>;
using Step = Eigen::Matrix<double, kDims, 1>;

struct Problem {
  const HandModel& model;
  const Keypoints& target;
  std::array<double, kHandKeypoints> weight;
  Bounds bounds;

  Residuals Residual(const Params& p) const {
    const Keypoints k = model.Keypoints(p);
    Residuals r;
    for (int i = 0; i < kHandKeypoints; ++i) r.segment<3>(3 * i) = weight[i] * (k[i] - target[i]);
    return r;
  }
};

// p moved by `step` in local coordinates; angles clamped to their bounds when `clamp`.
Params Moved(const Params& p, const Step& step, const Bounds& bounds, bool clamp) {
  Params out = p;
  for (int i = 0; i < 3; ++i) out[kHandPosition + i] += step[i];
  const Eigen::Vector3d w = step.segment<3>(3);
  Eigen::Quaterniond q(p[kHandQuaternion], p[kHandQuaternion + 1], p[kHandQuaternion + 2], p[kHandQuaternion + 3]);
  const double angle = w.norm();
  if (angle > 0) q = Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) * q;
  q.normalize();
  out[kHandQuaternion] = q.w();
  out[kHandQuaternion + 1] = q.x();
  out[kHandQuaternion + 2] = q.y();
  out[kHandQuaternion + 3] = q.z();
  for (int a = 0; a < kAngles; ++a) {
    double& v = out[7 + a];
    v += step[6 + a];
    if (clamp) v = std::clamp(v, bounds.lower[7 + a], bounds.upper[7 + a]);
  }
  return out;
}

Jacobian NumericJacobian(const Problem& problem, const Params& p) {
  Jacobian j;
  for (int d = 0; d < kDims; ++d) {
    const double h = d < 3 ? 1e-3 : 1e-6;  // mm, rad
    Step step = Step::Zero();
    step[d] = h;
    const Residuals plus = problem.Residual(Moved(p, step, problem.bounds, false));
    const Residuals minus = problem.Residual(Moved(p, -step, problem.bounds, false));
    j.col(d) = (plus - minus) / (2 * h);
  }
  return j;
}

struct LmResult {
  Params params;
  double cost;
  int iterations;
};

LmResult LevenbergMarquardt(const Problem& problem, Params p, const KeypointFitOptions& o) {
  Residuals r = problem.Residual(p);
  double cost = 0.5 * r.squaredNorm();
  double lambda = 1e-3;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    const Jacobian j = NumericJacobian(problem, p);
    const Eigen::Matrix<double, kDims, kDims> h = j.transpose() * j;
    Step g = j.transpose() * r;
    // Angles at a bound that the descent direction pushes outward stay where they are.
    std::array<bool, kDims> fixed{};
    for (int a = 0; a < kAngles; ++a) {
      const double v = p[7 + a];
      const double descent = -g[6 + a];
      fixed[6 + a] =
          (v <= problem.bounds.lower[7 + a] && descent < 0) || (v >= problem.bounds.upper[7 + a] && descent > 0);
    }
    bool accepted = false;
    double new_cost = cost;
    for (int attempt = 0; attempt < 12 && !accepted; ++attempt) {
      Eigen::Matrix<double, kDims, kDims> a = h;
      Step b = -g;
      for (int d = 0; d < kDims; ++d) {
        a(d, d) += lambda * h(d, d) + 1e-9;
        if (fixed[d]) {
          a.row(d).setZero();
          a.col(d).setZero();
          a(d, d) = 1;
          b[d] = 0;
        }
      }
      const Step step = a.ldlt().solve(b);
      const Params candidate = Moved(p, step, problem.bounds, true);
      const Residuals rc = problem.Residual(candidate);
      new_cost = 0.5 * rc.squaredNorm();
      if (std::isfinite(new_cost) && new_cost < cost) {
        accepted = true;
        p = candidate;
        r = rc;
        lambda = std::max(lambda / 3, 1e-12);
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) break;
    const double decrease = cost - new_cost;
    cost = new_cost;
    if (decrease < o.relative_tolerance * std::max(cost + decrease, 1e-300)) {
      ++it;
      break;
    }
  }
  return {p, cost, it};
}

// Rotation R and translation t with target ≈ R * source + t (least squares, no scale).
void Kabsch(const std::array<Eigen::Vector3d, kPalmKeypoints.size()>& source,
            const std::array<Eigen::Vector3d, kPalmKeypoints.size()>& target, Eigen::Matrix3d* r, Eigen::Vector3d* t) {
  Eigen::Vector3d cs = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) {
    cs += source[i];
    ct += target[i];
  }
  cs /= static_cast<double>(source.size());
  ct /= static_cast<double>(source.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < source.size(); ++i) cov += (target[i] - ct) * (source[i] - cs).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  *r = svd.matrixU() * d * svd.matrixV().transpose();
  *t = ct - *r * cs;
}

}  // namespace

std::string KeypointFitOptions::Validate() const {
  if (!(wrist_cmc_weight >= 0 && wrist_cmc_weight <= 1)) return "wrist_cmc_weight must be in [0, 1]";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(relative_tolerance > 0 && relative_tolerance < 1)) return "relative_tolerance must be in (0, 1)";
  return "";
}

KeypointFit FitHandToKeypoints(const HandModel& model, const Keypoints& keypoints_mm,
                               const KeypointFitOptions& options) {
  if (auto msg = options.Validate(); !msg.empty()) throw std::invalid_argument("KeypointFitOptions: " + msg);
  for (int i = 0; i < kHandKeypoints; ++i) {
    if (!keypoints_mm[i].allFinite()) {
      throw std::invalid_argument("FitHandToKeypoints: keypoint " + std::to_string(i) + " is not finite");
    }
  }
  Problem problem{model, keypoints_mm, {}, HandModel::ParamBounds()};
  problem.weight.fill(1.0);
  problem.weight[0] = problem.weight[1] = options.wrist_cmc_weight;

  // Rigid start: the open hand at the origin with identity orientation, aligned by its palm.
  Params open = HandModel::OpenPalmPose(Eigen::Vector3d::Zero(), model.side());
  open[kHandQuaternion] = 1;
  open[kHandQuaternion + 1] = open[kHandQuaternion + 2] = open[kHandQuaternion + 3] = 0;
  const Keypoints rest = model.Keypoints(open);
  std::array<Eigen::Vector3d, kPalmKeypoints.size()> source, target;
  for (size_t i = 0; i < kPalmKeypoints.size(); ++i) {
    source[i] = rest[kPalmKeypoints[i]];
    target[i] = keypoints_mm[kPalmKeypoints[i]];
  }
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  Kabsch(source, target, &r, &t);
  const Eigen::Quaterniond q(r);
  Params start = open;
  for (int i = 0; i < 3; ++i) start[kHandPosition + i] = t[i];
  start[kHandQuaternion] = q.w();
  start[kHandQuaternion + 1] = q.x();
  start[kHandQuaternion + 2] = q.y();
  start[kHandQuaternion + 3] = q.z();

  LmResult best = LevenbergMarquardt(problem, start, options);
  if (options.second_start) {
    Params flexed = start;
    for (int d = 1; d < kNumDigits; ++d) {
      flexed[DigitParam(d) + 1] = 45 * kDeg;
      flexed[DigitParam(d) + 2] = 50 * kDeg;
      flexed[DigitParam(d) + 3] = 30 * kDeg;
    }
    flexed[DigitParam(0) + 1] = 20 * kDeg;
    flexed[DigitParam(0) + 2] = 30 * kDeg;
    flexed[DigitParam(0) + 3] = 30 * kDeg;
    const LmResult second = LevenbergMarquardt(problem, flexed, options);
    if (second.cost < best.cost) best = second;
  }

  KeypointFit fit;
  fit.params = best.params;
  fit.iterations = best.iterations;
  const Keypoints k = model.Keypoints(fit.params);
  double sum = 0, sum_all = 0;
  for (int i = 0; i < kHandKeypoints; ++i) {
    const double e = (k[i] - keypoints_mm[i]).norm();
    sum_all += e;
    if (i >= kFirstComparable) {
      sum += e;
      fit.max_error_mm = std::max(fit.max_error_mm, e);
    }
  }
  fit.mean_error_mm = sum / (kHandKeypoints - kFirstComparable);
  fit.mean_error_all_mm = sum_all / kHandKeypoints;
  return fit;
}

}  // namespace mbtrack
