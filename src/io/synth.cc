#include "mbtrack/io/synth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "mbtrack/core/parallel.h"
#include "mbtrack/core/random.h"
#include "mbtrack/io/file_output.h"
#include "mbtrack/io/pose_records.h"
#include "mbtrack/io/sequence.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/render/tile_renderer.h"

#include <opencv2/imgcodecs.hpp>

namespace mbtrack {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Scene geometry relative to the hand's mean position (stage frame = the camera frame of the
// (0, 0) view; y down).
constexpr double kWallBehindMm = 700.0;
constexpr double kDeskBelowMm = 300.0;
constexpr double kDepthEdgeMm = 30.0;  // a jump this large between neighbours is a silhouette

// ---------------------------------------------------------------------------------------------
// Motions. A motion is a smooth function of time giving "controls": the wrist's displacement,
// three wrist rotations and the 20 finger angles. Everything is in degrees and mm here.

using FingerAngles = std::array<double, 20>;  // params 7..26, degrees

// Named hand shapes (degrees; per digit: abduction, then three flexions; thumb first).
constexpr FingerAngles kRelaxed = {10, 10, 10, 10, 5, 10, 12, 6, 0, 10, 12, 6, -4, 12, 14, 8, -8, 14, 16, 8};
constexpr FingerAngles kSpread = {30, 0, 0, 5, 10, 0, 3, 2, 2, 0, 3, 2, -6, 0, 3, 2, -12, 0, 3, 2};
constexpr FingerAngles kFist = {5, 35, 45, 40, 0, 80, 95, 60, 0, 82, 95, 60, 0, 82, 95, 60, 0, 80, 95, 60};
constexpr FingerAngles kPowerGrip = {25, 30, 25, 25, 2, 45, 60, 35, 0, 48, 62, 36, -2, 50, 62, 36, -4, 52, 60, 35};

struct Controls {
  Eigen::Vector3d offset_mm = Eigen::Vector3d::Zero();  // wrist displacement, stage frame
  double pronation = 0, flexion = 0, deviation = 0;     // about the hand's y, x, z (degrees)
  FingerAngles fingers = kRelaxed;
};

Controls Blend(const Controls& a, const Controls& b, double w) {
  Controls c;
  c.offset_mm = (1 - w) * a.offset_mm + w * b.offset_mm;
  c.pronation = (1 - w) * a.pronation + w * b.pronation;
  c.flexion = (1 - w) * a.flexion + w * b.flexion;
  c.deviation = (1 - w) * a.deviation + w * b.deviation;
  for (int i = 0; i < 20; ++i) c.fingers[i] = (1 - w) * a.fingers[i] + w * b.fingers[i];
  return c;
}

FingerAngles Mix(const FingerAngles& a, const FingerAngles& b, double w) {
  FingerAngles c;
  for (int i = 0; i < 20; ++i) c[i] = (1 - w) * a[i] + w * b[i];
  return c;
}

// 0 -> 1 -> 0 with period `period_s`, smooth (raised cosine).
double Pulse(double t, double period_s, double phase) {
  return 0.5 - 0.5 * std::cos(2 * kPi * (t / period_s + phase));
}

// Random per-sequence choices, drawn once so motions differ between seeds.
struct MotionDraw {
  std::array<double, 8> phase{};  // in [0, 1)
  double amplitude = 1.0;         // scales rotations and sways
  double speed = 1.0;             // scales frequencies
};

Controls Evaluate(HandMotion m, double t, const MotionDraw& d) {
  Controls c;
  const double a = d.amplitude, s = d.speed;
  const auto sine = [&](double hz, int k) { return std::sin(2 * kPi * (hz * s * t + d.phase[k])); };
  switch (m) {
    case HandMotion::kWaving:  // side to side about the wrist, fingers open
      c.deviation = 25 * a * sine(0.8, 0);
      c.flexion = 8 * a * sine(0.8, 1);
      c.pronation = 10 * sine(0.15, 2);
      c.offset_mm = {40 * a * sine(0.4, 3), 10 * sine(0.8, 4), 0};
      c.fingers = Mix(kRelaxed, kSpread, 0.7);
      break;
    case HandMotion::kPalmRotation:  // pronation/supination with a little tilt
      c.pronation = 70 * a * sine(0.25, 0);
      c.flexion = 15 * sine(0.18, 1);
      c.deviation = 5 * sine(0.3, 2);
      c.offset_mm = {0, 20 * sine(0.2, 3), 0};
      c.fingers = Mix(kRelaxed, kSpread, 0.3);
      break;
    case HandMotion::kFingers: {  // fingers curl one after the other, the thumb crosses
      const double period = 2.4 / s;
      for (int digit = 1; digit < kNumDigits; ++digit) {
        const double w = Pulse(t, period, d.phase[0] - digit / 6.0);
        for (int k = 1; k < 4; ++k) {
          const int i = 4 * digit + k;
          c.fingers[i] = kRelaxed[i] + w * (kFist[i] - kRelaxed[i]);
        }
        c.fingers[4 * digit] = kRelaxed[4 * digit] * (1 - w);
      }
      const double thumb = Pulse(t, period * 1.5, d.phase[1]);
      for (int k = 0; k < 4; ++k) c.fingers[k] = kSpread[k] + thumb * (kFist[k] - kSpread[k]);
      c.pronation = 10 * sine(0.1, 2);
      c.flexion = 6 * sine(0.13, 3);
      break;
    }
    case HandMotion::kGrasp: {  // open, reach, close on an object, release
      const double g = Pulse(t, 3.0 / s, d.phase[0]);
      c.fingers = Mix(kSpread, kPowerGrip, g);
      c.offset_mm = {10 * sine(0.2, 1), 15 * g, 40 * a * g};
      c.flexion = 20 * g;
      c.pronation = 25 * a * g - 10;
      c.deviation = 5 * sine(0.25, 2);
      break;
    }
    default:
      break;  // kEveryday: handled by the caller; two-hand motions: EvaluatePair
  }
  return c;
}

// The kEveryday and kInteraction schedules: `motions` in random orders (never the same one
// twice in a row), 2.5 to 4 s each; one-hand motions blend over 0.6 s, two-hand ones play one
// cycle per segment.
struct Segment {
  HandMotion motion;
  double start_s, period_s;
};

std::vector<Segment> Schedule(double duration_s, std::span<const HandMotion> motions, Rng& rng) {
  std::vector<Segment> segments;
  const int n = static_cast<int>(motions.size());
  double t = 0;
  while (t < duration_s) {
    std::vector<HandMotion> order(motions.begin(), motions.end());
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.UniformInt(i + 1)]);
    if (!segments.empty() && order[0] == segments.back().motion) std::swap(order[0], order[n - 1]);
    for (HandMotion m : order) {
      const double period = rng.Uniform(2.5, 4.0);
      segments.push_back({m, t, period});
      t += period;
    }
  }
  return segments;
}

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// stage_from_cam of the view: the camera on the sphere of radius D around the hand's mean
// position c = (0, 0, D), looking at c.
Eigen::Isometry3d StageFromCam(const SynthOptions& o) {
  const Eigen::Vector3d c(0, 0, o.distance_mm);
  const Eigen::Matrix3d r = Ry(-o.view_azimuth_deg * kDeg) * Rx(-o.view_elevation_deg * kDeg);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = c - r * c;
  return t;
}

// ---------------------------------------------------------------------------------------------
// Two-hand motions. A motion gives both hands' poses in the stage frame, relative to the pair's
// centre, as a smooth function of time. Contact motions place the hands a little into each other
// and name the axis along which SeparateHands pushes them back until they only touch.

constexpr double kPairHalfSpacingMm = 110.0;  // palm centre to the pair centre, side by side

// More hand shapes (degrees, as above).
constexpr FingerAngles kWrap = {15, 15, 30, 25, 0, 55, 80, 45, 0, 55, 80, 45, 0, 55, 80, 45, 0, 55, 80, 45};
constexpr FingerAngles kInterlace = {20, 5, 10, 10, 15, 50, 35, 15, 4, 50, 35, 15, -8, 50, 35, 15, -15, 50, 35, 15};
constexpr FingerAngles kPoint = {20, 30, 40, 30, 0, 0, 5, 5, 0, 80, 100, 60, 0, 80, 100, 60, 0, 80, 100, 60};

struct HandPose {
  Eigen::Vector3d palm_mm = Eigen::Vector3d::Zero();  // palm centre, from the pair centre
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // stage_from_hand
  FingerAngles fingers = kRelaxed;
};

struct PairPose {
  std::array<HandPose, 2> hands;  // left, right
  /// Direction from the right hand towards the left along which an overlap is resolved; zero:
  /// along the line between the palm centres.
  Eigen::Vector3d push_axis = Eigen::Vector3d::Zero();
};

// The rotation that takes the hand's +y (distal) to `distal` and +z (palmar) as close to
// `palmar` as it can.
Eigen::Quaterniond HandFrame(const Eigen::Vector3d& distal, const Eigen::Vector3d& palmar) {
  const Eigen::Vector3d y = distal.normalized();
  const Eigen::Vector3d z = (palmar - palmar.dot(y) * y).normalized();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return Eigen::Quaterniond(r);
}

// A person facing the camera: palms towards it, fingers up, the left hand on the image's right.
HandPose NaturalPose(int hand) {
  HandPose p;
  p.palm_mm = {hand == 0 ? kPairHalfSpacingMm : -kPairHalfSpacingMm, 0, 0};
  p.rotation = HandFrame({0, -1, 0}, {0, 0, -1});
  return p;
}

HandPose BlendPose(const HandPose& a, const HandPose& b, double w) {
  HandPose c;
  c.palm_mm = (1 - w) * a.palm_mm + w * b.palm_mm;
  c.rotation = a.rotation.slerp(w, b.rotation);
  c.fingers = Mix(a.fingers, b.fingers, w);
  return c;
}

PairPose BlendPair(const PairPose& a, const PairPose& b, double w) {
  PairPose c;
  for (int h = 0; h < 2; ++h) c.hands[h] = BlendPose(a.hands[h], b.hands[h], w);
  c.push_axis = (1 - w) * a.push_axis + w * b.push_axis;
  return c;
}

double Smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// 0 -> 1 -> 0 over `period_s` from t = 0, dwelling at both ends (apart, then in contact).
double Approach(double t, double period_s) { return Smoothstep((Pulse(t, period_s, 0.0) - 0.08) / 0.84); }

// Random per-sequence choices of the two-hand motions.
struct PairDraw {
  double amplitude = 1.0;  // scales sways
  double speed = 1.0;      // scales frequencies
  int front = 1;           // the hand that passes in front (0 left, 1 right)
  std::array<double, 4> phase{};
};

// Motion m at time t (s) of a cycle lasting period_s: every motion starts and ends with the
// hands side by side (NaturalPose), so cycles and motions chain smoothly.
PairPose EvaluatePair(HandMotion m, double t, double period_s, const PairDraw& d,
                      const HandModel& right_model) {
  PairPose p;
  for (int h = 0; h < 2; ++h) p.hands[h] = NaturalPose(h);
  const double a = d.amplitude;
  const auto sine = [&](double hz, int k) { return std::sin(2 * kPi * (hz * t + d.phase[k])); };
  const double g = Approach(t, period_s);
  switch (m) {
    case HandMotion::kCrossing: {  // swap sides, one 70 mm in front of the other, and back
      const double u = Pulse(t, period_s, 0.0);
      for (int h = 0; h < 2; ++h) {
        const double side = h == 0 ? 1.0 : -1.0;
        HandPose& hp = p.hands[h];
        hp.palm_mm = {side * kPairHalfSpacingMm * (1 - 2 * u), -side * 10 * a * sine(0.3, 0),
                      h == d.front ? -35.0 : 35.0};
        hp.rotation = Eigen::Quaterniond(Ry(side * 10 * u * kDeg) * Rz(-side * 8 * a * sine(0.4, 1) * kDeg)) *
                      hp.rotation;
        hp.fingers = Mix(kRelaxed, kSpread, 0.4 + 0.3 * sine(0.5, 2 + h));
      }
      break;
    }
    case HandMotion::kOneInFront: {  // depth first, then across; back the other way round
      const int f = d.front, b = 1 - f;
      const double side = f == 0 ? 1.0 : -1.0;  // the front hand's natural side
      const double gz = Smoothstep(g / 0.45), gx = Smoothstep((g - 0.25) / 0.75);
      const double back_x = -side * kPairHalfSpacingMm * (1 - 0.4 * gx);
      p.hands[b].palm_mm = {back_x, 5 * sine(0.3, 0), 0};
      p.hands[b].fingers = Mix(kRelaxed, kSpread, 0.5);
      p.hands[f].palm_mm = {side * kPairHalfSpacingMm + gx * (back_x - side * kPairHalfSpacingMm),
                            -15 * gx + 5 * sine(0.35, 1), -110 * gz};
      p.hands[f].rotation = Eigen::Quaterniond(Rz(side * 10 * a * gx * kDeg)) * p.hands[f].rotation;
      p.hands[f].fingers = Mix(kRelaxed, kSpread, 0.3 * gx);
      break;
    }
    case HandMotion::kClasping:
    case HandMotion::kInterleaved: {
      // The clasp frame: x from the right palm to the left; turned so the camera sees into it.
      const bool clasp = m == HandMotion::kClasping;
      const Eigen::Matrix3d view = Ry(-35 * kDeg) * Rx(-15 * kDeg) * Rz(8 * a * g * sine(0.4, 0) * kDeg);
      HandPose left, right;
      left.rotation = Eigen::Quaterniond(view) * HandFrame({0, -1, 0}, {-1, 0, 0});
      if (clasp) {  // handshake-like: the right fingers forward round the left hand's edge
        left.palm_mm = view * Eigen::Vector3d(12, 0, 0);
        right.palm_mm = view * Eigen::Vector3d(-12, 0, 2);
        right.rotation = Eigen::Quaterniond(view) * HandFrame({0, 0, -1}, {1, 0, 0});
        left.fingers = kWrap;
        right.fingers = kWrap;
      } else {  // prayer-like, the right hand half a finger over so the fingers interlace
        left.palm_mm = view * Eigen::Vector3d(14, 0, 0);
        right.palm_mm = view * Eigen::Vector3d(-14, 0, 9);
        right.rotation = Eigen::Quaterniond(view) * HandFrame({0, -1, 0}, {1, 0, 0});
        left.fingers = kInterlace;
        right.fingers = kInterlace;
      }
      const double gp = Smoothstep(g / 0.75), gr = Smoothstep(g / 0.6), gf = Smoothstep((g - 0.55) / 0.45);
      const HandPose* target[2] = {&left, &right};
      for (int h = 0; h < 2; ++h) {
        HandPose& hp = p.hands[h];
        hp.palm_mm = (1 - gp) * hp.palm_mm + gp * target[h]->palm_mm;
        hp.rotation = hp.rotation.slerp(gr, target[h]->rotation);
        hp.fingers = Mix(Mix(kRelaxed, kSpread, Smoothstep(g / 0.5)), target[h]->fingers, gf);
      }
      p.push_axis = view * Eigen::Vector3d::UnitX();
      break;
    }
    case HandMotion::kPalmTouch: {  // the right index tip onto the left palm, circling on it
      HandPose& left = p.hands[0];
      HandPose& right = p.hands[1];
      const Eigen::Vector3d palmar = Eigen::Vector3d(-std::sin(40 * kDeg), 0.15, -std::cos(40 * kDeg)).normalized();
      const HandPose left_target{{0.55 * kPairHalfSpacingMm, 0, 20}, HandFrame({0, -1, 0}, palmar), kSpread};
      const double gp = Smoothstep(g / 0.75), gr = Smoothstep(g / 0.6), gf = Smoothstep(g / 0.4);
      left = BlendPose(left, left_target, gr);
      // Where the index tip goes: into the palm (the push resolves it to touching), off its
      // centre by a small circle while in contact.
      const Eigen::Vector3d along_x = left_target.rotation * Eigen::Vector3d::UnitX();
      const Eigen::Vector3d along_y = left_target.rotation * Eigen::Vector3d::UnitY();
      const double circle = 2 * kPi * t / (0.5 * period_s);
      const Eigen::Vector3d tip = left_target.palm_mm + 8 * palmar +
                                  12 * g * (std::cos(circle) * along_x + std::sin(circle) * along_y);
      const Eigen::Vector3d into = -palmar;  // the index points into the palm
      // The right hand's rotation: palm down, turned so the index (not the hand axis) points at d.
      std::array<double, kHandParams> at_origin{};
      at_origin[3] = 1.0;
      for (int i = 0; i < 20; ++i) at_origin[7 + i] = kPoint[i] * kDeg;
      const auto k = right_model.Keypoints(at_origin);
      const Eigen::Quaterniond r0 = HandFrame(into, {0, 1, 0});
      const Eigen::Vector3d index_dir = r0 * (k[8] - k[5]).normalized();
      const Eigen::Quaterniond point = Eigen::Quaterniond::FromTwoVectors(index_dir, into) * r0;
      const HandPose right_target{tip - point * k[8], point, kPoint};
      const HandPose start = p.hands[1];
      right.palm_mm = (1 - gp) * start.palm_mm + gp * right_target.palm_mm;
      right.rotation = start.rotation.slerp(gr, right_target.rotation);
      right.fingers = Mix(kRelaxed, kPoint, gf);
      p.push_axis = into;
      break;
    }
    default:
      break;  // one-hand motions are not evaluated here; kInteraction: the caller
  }
  // Contacts are resolved by moving the hands apart alone (SeparateHands): opening the fingers
  // against the other hand made clasps fall open.
  return p;
}

// Default cycle of each two-hand motion, seconds.
double PairPeriodS(HandMotion m) {
  return m == HandMotion::kCrossing ? 3.4 : m == HandMotion::kOneInFront ? 3.6 : 4.0;
}

using PairParams = std::array<std::array<double, kHandParams>, 2>;

double PairInterpenetrationMm(const std::array<HandModel, 2>& models, const PairParams& p) {
  HandKinematics a, b;
  models[0].Compute(p[0], &a);
  models[1].Compute(p[1], &b);
  return HandInterpenetrationMm(a, b);
}

// Resolves an overlap beyond kSynthInterpenetrationToleranceMm: the hands move apart along
// `axis` (from the right hand to the left, each by half) by the least distance (to ~0.03 mm) at
// which they clear, so they end up touching. Returns the distance moved, mm.
double SeparateHands(const std::array<HandModel, 2>& models, const Eigen::Vector3d& axis, PairParams* p) {
  constexpr double kTol = kSynthInterpenetrationToleranceMm;
  if (PairInterpenetrationMm(models, *p) <= kTol) return 0;
  const auto moved = [&](double s) {
    PairParams q = *p;
    for (int j = 0; j < 3; ++j) {
      q[0][j] += 0.5 * s * axis[j];
      q[1][j] -= 0.5 * s * axis[j];
    }
    return q;
  };
  const auto clear = [&](double s) { return PairInterpenetrationMm(models, moved(s)) <= kTol; };
  // The least push (1 mm steps, then bisection to ~0.03 mm) that clears the overlap.
  double lo = 0, hi = 1;
  while (hi < 400 && !clear(hi)) {
    lo = hi;
    hi += 1;
  }
  for (int it = 0; it < 5; ++it) {
    const double mid = 0.5 * (lo + hi);
    (clear(mid) ? hi : lo) = mid;
  }
  *p = moved(hi);
  return hi;
}

std::vector<std::vector<double>> SynthesizePair(const SynthOptions& o) {
  Rng rng(o.seed);
  PairDraw draw;
  draw.amplitude = rng.Uniform(0.85, 1.15);
  draw.speed = rng.Uniform(0.85, 1.15);
  draw.front = static_cast<int>(rng.UniformInt(2));
  for (double& p : draw.phase) p = rng.Uniform();
  const double duration_s = o.frames / o.fps;
  static constexpr HandMotion kPairMotions[] = {HandMotion::kCrossing, HandMotion::kOneInFront,
                                                HandMotion::kClasping, HandMotion::kInterleaved,
                                                HandMotion::kPalmTouch};
  const std::vector<Segment> segments =
      o.motion == HandMotion::kInteraction
          ? Schedule(duration_s, kPairMotions, rng)
          : std::vector<Segment>{{o.motion, 0.0, PairPeriodS(o.motion) / draw.speed}};
  std::array<double, 6> drift_phase;
  for (double& p : drift_phase) p = rng.Uniform();
  const Eigen::Matrix3d tilt = Rx(rng.Uniform(-8, 8) * kDeg) * Ry(rng.Uniform(-12, 12) * kDeg) *
                               Rz(rng.Uniform(-5, 5) * kDeg);

  const std::array<HandModel, 2> models = {HandModel(HandSpec::Default(), Side::kLeft),
                                           HandModel(HandSpec::Default(), Side::kRight)};
  const Eigen::Vector3d centre(0, 0, o.distance_mm);
  const Eigen::Isometry3d cam_from_stage = StageFromCam(o).inverse();
  std::vector<std::vector<double>> out(o.frames);
  constexpr double kBlendS = 0.6;
  for (int i = 0; i < o.frames; ++i) {
    const double t = i / o.fps;
    size_t k = 0;
    while (k + 1 < segments.size() && segments[k + 1].start_s <= t) ++k;
    const auto at = [&](size_t s) {
      return EvaluatePair(segments[s].motion, t - segments[s].start_s, segments[s].period_s, draw, models[1]);
    };
    PairPose pose = at(k);
    if (k > 0 && t - segments[k].start_s < kBlendS) {
      pose = BlendPair(at(k - 1), pose, Smoothstep((t - segments[k].start_s) / kBlendS));
    }
    const auto sine = [&](double hz, int j) { return std::sin(2 * kPi * (hz * t + drift_phase[j])); };
    const Eigen::Vector3d drift(15 * sine(0.07, 0), 10 * sine(0.11, 1), 20 * sine(0.05, 2));
    const Eigen::Matrix3d sway = Rx(4 * sine(0.09, 3) * kDeg) * Ry(5 * sine(0.06, 4) * kDeg);
    PairParams p{};
    for (int h = 0; h < 2; ++h) {
      const HandPose& hp = pose.hands[h];
      const Eigen::Vector3d palm = centre + drift + tilt * sway * hp.palm_mm;
      const Eigen::Quaterniond q(tilt * sway * hp.rotation.toRotationMatrix());
      p[h][0] = palm.x();
      p[h][1] = palm.y();
      p[h][2] = palm.z();
      p[h][3] = q.w();
      p[h][4] = q.x();
      p[h][5] = q.y();
      p[h][6] = q.z();
      for (int digit = 0; digit < kNumDigits; ++digit) {
        for (int j = 0; j < 4; ++j) {
          const double lo = kHandAngleBoundsDeg[digit][j][0], hi = kHandAngleBoundsDeg[digit][j][1];
          p[h][DigitParam(digit) + j] = std::clamp(hp.fingers[4 * digit + j], lo, hi) * kDeg;
        }
      }
    }
    Eigen::Vector3d axis = tilt * sway * pose.push_axis;
    if (axis.norm() < 1e-6) axis = Eigen::Vector3d(p[0][0] - p[1][0], p[0][1] - p[1][1], p[0][2] - p[1][2]);
    SeparateHands(models, axis.normalized(), &p);
    // To the camera frame.
    out[i].resize(2 * kHandParams);
    for (int h = 0; h < 2; ++h) {
      const Eigen::Vector3d palm = cam_from_stage * Eigen::Vector3d(p[h][0], p[h][1], p[h][2]);
      const Eigen::Quaterniond q(cam_from_stage.linear() *
                                 Eigen::Quaterniond(p[h][3], p[h][4], p[h][5], p[h][6]).toRotationMatrix());
      double* dst = out[i].data() + h * kHandParams;
      std::copy(p[h].begin(), p[h].end(), dst);
      dst[0] = palm.x();
      dst[1] = palm.y();
      dst[2] = palm.z();
      dst[3] = q.w();
      dst[4] = q.x();
      dst[5] = q.y();
      dst[6] = q.z();
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Textures and noise.

std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Smooth value noise in [-1, 1] on a unit lattice.
double ValueNoise(double x, double y, std::uint64_t salt) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  auto lattice = [&](std::int64_t i, std::int64_t j) {
    const std::uint64_t h = Mix64(static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
                                  static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL ^ salt);
    return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
  };
  const double u = x - fx, v = y - fy;
  const double su = u * u * (3 - 2 * u), sv = v * v * (3 - 2 * v);
  const double top = lattice(ix, iy) + su * (lattice(ix + 1, iy) - lattice(ix, iy));
  const double bottom = lattice(ix, iy + 1) + su * (lattice(ix + 1, iy + 1) - lattice(ix, iy + 1));
  return top + sv * (bottom - top);
}

// Approximately standard normal from one 64-bit draw (Irwin-Hall sum of four 16-bit uniforms):
// cheap enough for per-channel colour noise; depth noise uses Rng::Normal.
double QuickNormal(Rng& rng) {
  const std::uint64_t r = rng.NextU64();
  const double sum = static_cast<double>((r & 0xFFFF) + ((r >> 16) & 0xFFFF) + ((r >> 32) & 0xFFFF) +
                                         (r >> 48)) /
                     65536.0;
  return (sum - 2.0) * std::sqrt(3.0);
}

std::uint8_t ToByte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

Rgb8 Scaled(const Rgb8& c, double k) { return {ToByte(c[0] * k), ToByte(c[1] * k), ToByte(c[2] * k)}; }

// Zeroes *m, reallocating only when its size changes.
void Reset(Image<std::uint8_t>* m, int w, int h) {
  if (m->width() != w || m->height() != h) *m = Image<std::uint8_t>(w, h, 0);
  std::fill(m->pixels().begin(), m->pixels().end(), std::uint8_t{0});
}

double Vignette(int x, int y, const Intrinsics& k) {
  const double dx = (x - 0.5 * (k.width - 1)) / (0.5 * k.width);
  const double dy = (y - 0.5 * (k.height - 1)) / (0.5 * k.width);
  return 1.0 - 0.18 * (dx * dx + dy * dy);
}

// ---------------------------------------------------------------------------------------------
// The person scene: static head, hair, neck, torso (and, with one hand, the other arm hanging),
// rendered once; per frame a forearm from each wrist towards its elbow and a sleeve from the
// elbow to the shoulder, rendered with the hands so they occlude each other.

constexpr std::uint8_t kForearmLabel = 100;  // + hand index; kForearmLabel + 2: the hanging arm
constexpr std::uint8_t kHeadLabel = 110;
constexpr std::uint8_t kNeckLabel = 111;
constexpr std::uint8_t kSleeveLabel = kNonSkinLabelBit | 10;  // elbows and upper arms
constexpr std::uint8_t kHairLabel = kNonSkinLabelBit | 20;
constexpr std::uint8_t kTorsoLabel = kNonSkinLabelBit | 21;
constexpr int kArmPrimitives = 3;          // forearm, elbow, upper arm
constexpr double kForearmThickness = 0.65;  // of its width
constexpr double kForearmIntoPalmMm = 14;   // the forearm starts inside the palm's wrist cap

SceneEntity EntityOfLabel(std::uint8_t label) {
  if (label >= 1 && label <= kHandPrimitives) return SceneEntity::kHand;
  if (label > kHandPrimitives && label <= 2 * kHandPrimitives) return SceneEntity::kSecondHand;
  switch (label) {
    case kForearmLabel:
    case kForearmLabel + 1:
    case kForearmLabel + 2: return SceneEntity::kForearm;
    case kHeadLabel: return SceneEntity::kHead;
    case kNeckLabel: return SceneEntity::kNeck;
    case kSleeveLabel: return SceneEntity::kSleeve;
    case kHairLabel: return SceneEntity::kHair;
    case kTorsoLabel: return SceneEntity::kTorso;
    default: return SceneEntity::kNothing;
  }
}

bool IsSkinEntity(SceneEntity e) {
  return e == SceneEntity::kHand || e == SceneEntity::kSecondHand || e == SceneEntity::kForearm ||
         e == SceneEntity::kHead || e == SceneEntity::kNeck;
}

Primitive MakeEllipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, std::uint8_t label) {
  Primitive p;
  p.kind = PrimitiveKind::kEllipsoid;
  p.label = label;
  p.world_from_unit = Eigen::Translation3d(centre) * Eigen::Scaling(radii);
  return p;
}

// A truncated cone from a to b with an elliptic cross-section: half-width `half_width` along
// `width_dir` (made orthogonal to b - a), `thickness` times that across, both scaled by `taper`
// at b.
Primitive MakeEllipticCone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double half_width,
                           double thickness, double taper, const Eigen::Vector3d& width_dir,
                           std::uint8_t label, bool capped) {
  const Eigen::Vector3d axis = b - a;
  const Eigen::Vector3d along = axis.normalized();
  Eigen::Vector3d e1 = width_dir - width_dir.dot(along) * along;
  if (e1.norm() < 1e-6) e1 = along.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = along.cross(e1);
  Primitive p;
  p.kind = PrimitiveKind::kCone;
  p.capped = capped;
  p.label = label;
  p.taper = taper;
  Eigen::Matrix3d m;
  m.col(0) = half_width * e1;
  m.col(1) = half_width * thickness * e2;
  m.col(2) = axis;
  p.world_from_unit.linear() = m;
  p.world_from_unit.translation() = a;
  return p;
}

// Lambert shading 0..1 at (x, y) from the depth of neighbours with the same entity and a
// depth within 15 mm (central differences where possible); 0.8 when there are none.
double LambertAt(const Image<float>& depth, const Image<std::uint8_t>& entity, const Camera& camera,
                 int x, int y) {
  const int w = depth.width(), h = depth.height();
  const float z = depth(x, y);
  const std::uint8_t e = entity(x, y);
  auto same = [&](int u, int v) {
    return u >= 0 && v >= 0 && u < w && v < h && entity(u, v) == e && std::abs(depth(u, v) - z) < 15;
  };
  const int xl = same(x - 1, y) ? x - 1 : x, xr = same(x + 1, y) ? x + 1 : x;
  const int yu = same(x, y - 1) ? y - 1 : y, yd = same(x, y + 1) ? y + 1 : y;
  if (xl == xr || yu == yd) return 0.8;
  Eigen::Vector3d n = (camera.Unproject(xr, y, depth(xr, y)) - camera.Unproject(xl, y, depth(xl, y)))
                          .cross(camera.Unproject(x, yd, depth(x, yd)) - camera.Unproject(x, yu, depth(x, yu)));
  if (n.z() > 0) n = -n;  // towards the camera
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.3, -0.7, -0.65).normalized();
  return std::max(0.0, n.normalized().dot(to_light));
}

// Draws the person of a kPerson scene around the hands of the first frame (stage frame = the
// camera frame of the (0, 0) view; y down, z away from the camera) and returns it in the camera
// frame, with its static primitives. Its own random stream: the hands' motion is that of the
// other scenes for the same seed.
PersonLayout DrawPerson(const SynthOptions& o, std::span<const HandModel> models, std::span<const double> params0,
                        const Eigen::Isometry3d& stage_from_cam, std::vector<Primitive>* statics) {
  Rng rng(o.seed ^ 0x9E250A1157A6E5ULL);
  PersonLayout person;
  const int hands = static_cast<int>(models.size());
  std::vector<Eigen::Vector3d> palm(hands), down(hands), width_dir(hands);
  std::vector<double> side(hands);  // +1: the body lies to +x of this hand (a right hand)
  Eigen::Vector3d palms_mean = Eigen::Vector3d::Zero();
  for (int h = 0; h < hands; ++h) {
    const std::span<const double> p = params0.subspan(h * kHandParams, kHandParams);
    const Eigen::Matrix3d r =
        stage_from_cam.linear() * Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
    palm[h] = stage_from_cam * Eigen::Vector3d(p[0], p[1], p[2]);
    down[h] = -r.col(1);  // from the fingers towards the wrist
    width_dir[h] = r.col(0);
    side[h] = models[h].side() == Side::kRight ? 1.0 : -1.0;
    palms_mean += palm[h] / hands;
  }
  const Eigen::Vector3d radii(rng.Uniform(70, 80), rng.Uniform(96, 108), rng.Uniform(86, 95));
  Eigen::Vector3d head;
  person.beside_face = hands == 1 && rng.Uniform() < 0.3;
  if (hands == 2) {
    head = palms_mean + Eigen::Vector3d(rng.Uniform(-50, 50), -rng.Uniform(50, 260), radii.z() + rng.Uniform(150, 400));
  } else if (person.beside_face) {  // waving beside the face, the face front -40 to +80 mm from the palm
    head = palm[0] + Eigen::Vector3d(side[0] * rng.Uniform(190, 280), rng.Uniform(-60, 40),
                                     radii.z() + rng.Uniform(-40, 80));
  } else {  // in front of the body, the face 150-400 mm behind the hand
    head = palm[0] + Eigen::Vector3d(side[0] * rng.Uniform(-40, 220), -rng.Uniform(-20, 320),
                                     radii.z() + rng.Uniform(150, 400));
  }
  // Keep the face in view (of the (0, 0) view): its centre at least 70 px inside the image.
  const Intrinsics& k = o.intrinsics;
  const double margin = 70;
  head.x() = std::clamp(head.x(), (margin - k.cx) * head.z() / k.fx, (k.width - 1 - margin - k.cx) * head.z() / k.fx);
  head.y() = std::clamp(head.y(), (margin - k.cy) * head.z() / k.fy, (k.height - 1 - margin - k.cy) * head.z() / k.fy);

  const double torso_half_width = rng.Uniform(165, 195), torso_half_depth = rng.Uniform(95, 115);
  const double shoulder_y = head.y() + radii.y() + 60;
  const double torso_z = head.z() + 40;
  person.forearm_length_mm = rng.Uniform(240, 270);
  person.wrist_half_width_mm = rng.Uniform(28, 33);
  person.elbow_half_width_mm = rng.Uniform(38, 44);
  static const Rgb8 kClothes[] = {{38, 48, 92}, {112, 112, 118}, {42, 82, 56}, {32, 32, 36}, {218, 220, 224}, {58, 92, 158}};
  static const Rgb8 kHair[] = {{28, 24, 22}, {58, 40, 30}, {128, 126, 124}};
  person.clothing = kClothes[rng.UniformInt(std::size(kClothes))];
  person.hair = kHair[rng.UniformInt(std::size(kHair))];
  const double wall_z = head.z() + rng.Uniform(500, 1300);
  for (int h = 0; h < hands; ++h) {
    // Down the hand's axis, tilted back towards the body and out to the hand's side.
    const double back = (person.beside_face ? rng.Uniform(10, 30) : rng.Uniform(20, 50)) * kDeg;
    const double out = rng.Uniform(0, 25) * kDeg;
    const Eigen::Vector3d dir =
        (down[h] + std::tan(back) * Eigen::Vector3d::UnitZ() - side[h] * std::tan(out) * Eigen::Vector3d::UnitX())
            .normalized();
    person.forearm_dir.push_back(dir);
    person.shoulder_mm.push_back({head.x() - side[h] * (torso_half_width - 45), shoulder_y + 35, torso_z});
  }
  person.head_mm = head;
  person.head_radii_mm = radii;
  person.wall_depth_mm = wall_z;

  // Static primitives, stage frame.
  statics->clear();
  statics->push_back(MakeEllipsoid(head, radii, kHeadLabel));
  statics->push_back(MakeEllipsoid(head + Eigen::Vector3d(0, -0.25 * radii.y(), 0.12 * radii.z()),
                                   Eigen::Vector3d(1.07 * radii.x(), 0.9 * radii.y(), 1.05 * radii.z()), kHairLabel));
  const double neck = rng.Uniform(50, 57);
  statics->push_back(MakeEllipticCone(head + Eigen::Vector3d(0, 0.5 * radii.y(), 0.12 * radii.z()),
                                      head + Eigen::Vector3d(0, radii.y() + 80, 0.15 * radii.z()), neck, 0.95, 1.0,
                                      Eigen::Vector3d::UnitX(), kNeckLabel, false));
  const Eigen::Vector3d torso_top(head.x(), shoulder_y + 70, torso_z);
  statics->push_back(MakeEllipsoid(torso_top, {torso_half_width, 75, torso_half_depth}, kTorsoLabel));
  statics->push_back(MakeEllipticCone(torso_top, torso_top + Eigen::Vector3d(0, 1000, 0), torso_half_width,
                                      torso_half_depth / torso_half_width, 1.0, Eigen::Vector3d::UnitX(),
                                      kTorsoLabel, true));
  // Arms hanging at the body's sides: sleeve, then a skin forearm. With one hand shown, the
  // other arm; with no hand shown, both.
  std::vector<double> hanging;  // +1: on the body's +x side
  if (!o.show_hands) {
    hanging = {1.0, -1.0};
  } else if (hands == 1) {
    hanging = {side[0]};
  }
  for (double hs : hanging) {
    const Eigen::Vector3d shoulder(head.x() + hs * (torso_half_width - 45), shoulder_y + 35, torso_z);
    const Eigen::Vector3d elbow = shoulder + Eigen::Vector3d(hs * 25, 300, 10);
    const double r = person.elbow_half_width_mm;
    statics->push_back(MakeEllipticCone(shoulder, elbow, 50, 1.0, (r + 3) / 50, Eigen::Vector3d::UnitX(),
                                        kSleeveLabel, false));
    statics->push_back(MakeEllipsoid(elbow, Eigen::Vector3d::Constant(r + 3), kSleeveLabel));
    statics->push_back(MakeEllipticCone(elbow, elbow + Eigen::Vector3d(hs * 10, person.forearm_length_mm, -20),
                                        r, kForearmThickness, person.wrist_half_width_mm / r,
                                        Eigen::Vector3d::UnitX(), kForearmLabel + 2, true));
  }
  // To the camera frame.
  const Eigen::Isometry3d cam_from_stage = stage_from_cam.inverse();
  for (Primitive& p : *statics) p.world_from_unit = cam_from_stage * p.world_from_unit;
  person.head_mm = cam_from_stage * person.head_mm;
  for (int h = 0; h < hands; ++h) {
    person.forearm_dir[h] = cam_from_stage.linear() * person.forearm_dir[h];
    person.shoulder_mm[h] = cam_from_stage * person.shoulder_mm[h];
  }
  return person;
}

// The arms of frame `params` (camera frame): per hand a skin forearm from inside the palm's
// wrist cap towards the elbow, an elbow and an upper arm to the shoulder (clothing).
int MakeArms(const PersonLayout& person, std::span<const HandModel> models, std::span<const double> params,
             std::span<Primitive> out) {
  int n = 0;
  for (size_t h = 0; h < models.size(); ++h) {
    const std::span<const double> p = params.subspan(h * kHandParams, kHandParams);
    const Eigen::Vector3d wrist = models[h].Keypoints(p)[0];
    const Eigen::Matrix3d r = Eigen::Quaterniond(p[3], p[4], p[5], p[6]).normalized().toRotationMatrix();
    const Eigen::Vector3d dir = person.forearm_dir[h];
    const Eigen::Vector3d start = wrist - kForearmIntoPalmMm * dir;
    const Eigen::Vector3d elbow = wrist + person.forearm_length_mm * dir;
    const double we = person.wrist_half_width_mm, ee = person.elbow_half_width_mm;
    out[n++] = MakeEllipticCone(start, elbow, we, kForearmThickness, ee / we, r.col(0),
                                static_cast<std::uint8_t>(kForearmLabel + h), true);
    out[n++] = MakeEllipsoid(elbow, Eigen::Vector3d::Constant(ee + 3), kSleeveLabel);
    out[n++] = MakeEllipticCone(elbow, person.shoulder_mm[h], ee + 3, 1.0, 50 / (ee + 3), Eigen::Vector3d::UnitX(),
                                kSleeveLabel, false);
  }
  return n;
}

// Marks depth lost at grazing angles: the angle between the surface normal (from the clean
// depth's neighbours on the same surface) and the viewing ray exceeds `angle_deg`, lost with a
// probability rising linearly to 1 at 90 degrees.
void MarkGrazingLosses(const Image<float>& clean, const Camera& camera, double angle_deg, Rng& rng,
                       Image<std::uint8_t>* lost) {
  const int w = clean.width(), h = clean.height();
  const double cos_start = std::cos(angle_deg * kDeg);
  const Intrinsics& k = camera.intrinsics;
  auto same = [&](int x, int y, float z) {
    return x >= 0 && y >= 0 && x < w && y < h && clean(x, y) > 0 && std::abs(clean(x, y) - z) < 15;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float z = clean(x, y);
      if (z <= 0) continue;
      const int xl = same(x - 1, y, z) ? x - 1 : x, xr = same(x + 1, y, z) ? x + 1 : x;
      const int yu = same(x, y - 1, z) ? y - 1 : y, yd = same(x, y + 1, z) ? y + 1 : y;
      if (xl == xr || yu == yd) continue;  // a silhouette: the band's business
      const Eigen::Vector3d n = (camera.Unproject(xr, y, clean(xr, y)) - camera.Unproject(xl, y, clean(xl, y)))
                                    .cross(camera.Unproject(x, yd, clean(x, yd)) -
                                           camera.Unproject(x, yu, clean(x, yu)));
      const Eigen::Vector3d ray((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const double nn = n.norm();
      if (nn <= 0) continue;
      const double c = std::abs(n.dot(ray)) / (nn * ray.norm());  // cos of the angle to the ray
      if (c >= cos_start) continue;
      const double p = 1.0 - c / cos_start;  // ~linear in the angle near 90 degrees
      if (rng.Uniform() < p) (*lost)(x, y) = 1;
    }
  }
}

// An 8-bit single-channel PNG of the values themselves (the label/ images).
void WriteLabelValuesPng(const std::string& path, const Image<std::uint8_t>& values) {
  const cv::Mat m(values.height(), values.width(), CV_8UC1, const_cast<std::uint8_t*>(values.row(0)));
  std::vector<std::uint8_t> png;
  try {
    if (!cv::imencode(".png", m, png, {cv::IMWRITE_PNG_COMPRESSION, 1})) png.clear();
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot encode PNG: " + e.what());
  }
  if (png.empty()) throw std::runtime_error(path + ": cannot encode PNG");
  WritePngBytes(path, png);
}

}  // namespace

const char* HandMotionName(HandMotion motion) {
  switch (motion) {
    case HandMotion::kWaving: return "waving";
    case HandMotion::kPalmRotation: return "palm_rotation";
    case HandMotion::kFingers: return "fingers";
    case HandMotion::kGrasp: return "grasp";
    case HandMotion::kEveryday: return "everyday";
    case HandMotion::kCrossing: return "crossing";
    case HandMotion::kOneInFront: return "one_in_front";
    case HandMotion::kClasping: return "clasping";
    case HandMotion::kInterleaved: return "interleaved_fingers";
    case HandMotion::kPalmTouch: return "palm_touch";
    case HandMotion::kInteraction: return "interaction";
  }
  return "?";
}

HandMotion ParseHandMotion(const std::string& name) {
  for (int i = 0; i <= static_cast<int>(HandMotion::kInteraction); ++i) {
    if (name == HandMotionName(static_cast<HandMotion>(i))) return static_cast<HandMotion>(i);
  }
  throw std::invalid_argument("unknown motion \"" + name +
                              "\" (one hand: waving, palm_rotation, fingers, grasp or everyday; two hands: "
                              "crossing, one_in_front, clasping, interleaved_fingers, palm_touch or "
                              "interaction)");
}

bool IsTwoHandMotion(HandMotion motion) { return motion >= HandMotion::kCrossing; }

HandMotion DefaultMotion(int hands) { return hands == 2 ? HandMotion::kInteraction : HandMotion::kEveryday; }

const char* SkinToneName(SkinTone tone) {
  static const char* const kNames[] = {"light", "medium", "tan", "brown", "dark"};
  return kNames[static_cast<int>(tone)];
}

SkinTone ParseSkinTone(const std::string& name) {
  for (int i = 0; i < 5; ++i) {
    if (name == SkinToneName(static_cast<SkinTone>(i))) return static_cast<SkinTone>(i);
  }
  throw std::invalid_argument("unknown skin tone \"" + name + "\" (light, medium, tan, brown or dark)");
}

Rgb8 SkinToneColor(SkinTone tone) {
  static const Rgb8 kTones[] = {{241, 194, 167}, {224, 172, 138}, {198, 134, 99}, {141, 85, 54}, {92, 58, 40}};
  return kTones[static_cast<int>(tone)];
}

void SynthOptions::DisableSensorEffects() {
  disparity_step_px = 0;
  projector_shadows = false;
  silhouette_band_px = 0;
  dropout_pct = 0;
  silhouette_drop_probability = 1.0;
  grazing_angle_deg = 0;
  holes_per_frame = 0;
}

void SynthOptions::ApplySensorPreset(SensorPreset preset) {
  const SynthOptions defaults;
  depth_noise_mm = defaults.depth_noise_mm;
  disparity_step_px = defaults.disparity_step_px;
  baseline_mm = defaults.baseline_mm;
  projector_shadows = defaults.projector_shadows;
  silhouette_band_px = defaults.silhouette_band_px;
  silhouette_drop_probability = defaults.silhouette_drop_probability;
  dropout_pct = defaults.dropout_pct;
  grazing_angle_deg = defaults.grazing_angle_deg;
  holes_per_frame = defaults.holes_per_frame;
  switch (preset) {
    case SensorPreset::kDefault:
      break;
    case SensorPreset::kKinect1:  // as ../shared/realdata/hand/*-kinect (meta.json "realism")
      depth_noise_mm = 1.5;
      silhouette_band_px = 2;
      silhouette_drop_probability = 0.6;
      dropout_pct = 0.5;
      grazing_angle_deg = 72;
      holes_per_frame = 12;
      break;
    case SensorPreset::kClean:
      DisableSensorEffects();
      break;
  }
}

const char* SensorPresetName(SensorPreset preset) {
  switch (preset) {
    case SensorPreset::kDefault: return "default";
    case SensorPreset::kKinect1: return "kinect1";
    case SensorPreset::kClean: return "clean";
  }
  return "?";
}

SensorPreset ParseSensorPreset(const std::string& name) {
  for (SensorPreset p : {SensorPreset::kDefault, SensorPreset::kKinect1, SensorPreset::kClean}) {
    if (name == SensorPresetName(p)) return p;
  }
  throw std::invalid_argument("unknown sensor \"" + name + "\" (default, kinect1 or clean)");
}

const char* SynthSceneName(SynthScene scene) {
  switch (scene) {
    case SynthScene::kWallAndDesk: return "wall_desk";
    case SynthScene::kNone: return "none";
    case SynthScene::kPerson: return "person";
  }
  return "?";
}

SynthScene ParseSynthScene(const std::string& name) {
  for (SynthScene s : {SynthScene::kWallAndDesk, SynthScene::kNone, SynthScene::kPerson}) {
    if (name == SynthSceneName(s)) return s;
  }
  throw std::invalid_argument("--scene must be wall_desk, none or person, got \"" + name + "\"");
}

std::string SynthOptions::Validate() const {
  if (frames < 1 || frames > 100000) return "--frames must be in [1, 100000]";
  if (!(fps > 0 && fps <= 1000)) return "fps must be in (0, 1000]";
  if (hands != 1 && hands != 2) return "--hands must be 1 or 2, got " + std::to_string(hands);
  if (hands == 1 && IsTwoHandMotion(motion)) {
    return std::string("--motion ") + HandMotionName(motion) + " moves two hands: give --hands 2";
  }
  if (hands == 2 && !IsTwoHandMotion(motion)) {
    return std::string("--motion ") + HandMotionName(motion) +
           " moves one hand; with --hands 2 use crossing, one_in_front, clasping, interleaved_fingers, "
           "palm_touch or interaction";
  }
  if (!(distance_mm >= 300 && distance_mm <= 5000)) {
    return "--distance-mm must be in [300, 5000] (the paper: 500 to 2500)";
  }
  if (!(std::abs(view_azimuth_deg) <= 180)) return "--view azimuth must be in [-180, 180] degrees";
  if (!(std::abs(view_elevation_deg) <= 89)) return "--view elevation must be in [-89, 89] degrees";
  if (auto msg = intrinsics.Validate(); !msg.empty()) return msg;
  if (!(depth_noise_mm >= 0 && depth_noise_mm <= 500)) return "--depth-noise-mm must be in [0, 500]";
  if (!(skin_flip_pct >= 0 && skin_flip_pct <= 100)) return "--skin-flip-pct must be in [0, 100]";
  if (!(disparity_step_px >= 0 && disparity_step_px <= 4)) return "disparity step must be in [0, 4] px";
  if (!(baseline_mm > 0 && baseline_mm <= 500)) return "baseline must be in (0, 500] mm";
  if (silhouette_band_px < 0 || silhouette_band_px > 20) return "silhouette band must be in [0, 20] px";
  if (!(dropout_pct >= 0 && dropout_pct <= 100)) return "--dropout-pct must be in [0, 100]";
  if (!(silhouette_drop_probability >= 0 && silhouette_drop_probability <= 1)) {
    return "silhouette drop probability must be in [0, 1]";
  }
  if (!(grazing_angle_deg == 0 || (grazing_angle_deg >= 30 && grazing_angle_deg < 90))) {
    return "grazing angle must be 0 (off) or in [30, 90) degrees";
  }
  if (!(holes_per_frame >= 0 && holes_per_frame <= 10000)) return "holes per frame must be in [0, 10000]";
  if (!(min_range_mm >= 0 && max_range_mm > min_range_mm && max_range_mm <= 16000)) {
    return "the depth range must satisfy 0 <= min < max <= 16000 mm";
  }
  if (!(color_noise >= 0 && color_noise <= 100)) return "colour noise must be in [0, 100]";
  if (!(depth_scale_mm > 0 && depth_scale_mm <= 100)) return "depth scale must be in (0, 100] mm";
  if (threads < 0 || threads > 256) return "--threads must be in [0, 256] (0 = all cores)";
  return {};
}

std::vector<std::vector<double>> SynthesizeMotion(const SynthOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (o.hands == 2) return SynthesizePair(o);
  Rng rng(o.seed);
  MotionDraw draw;
  for (double& p : draw.phase) p = rng.Uniform();
  draw.amplitude = rng.Uniform(0.85, 1.15);
  draw.speed = rng.Uniform(0.85, 1.15);
  const double duration_s = o.frames / o.fps;
  static constexpr HandMotion kOneHandMotions[] = {HandMotion::kWaving, HandMotion::kPalmRotation,
                                                   HandMotion::kFingers, HandMotion::kGrasp};
  const std::vector<Segment> segments = o.motion == HandMotion::kEveryday
                                            ? Schedule(duration_s, kOneHandMotions, rng)
                                            : std::vector<Segment>{{o.motion, 0.0, 0.0}};
  // A slow drift of the whole hand and a per-sequence tilt, so no two seeds look alike.
  std::array<double, 6> drift_phase;
  for (double& p : drift_phase) p = rng.Uniform();
  const Eigen::Matrix3d tilt = Rx(rng.Uniform(-10, 10) * kDeg) * Ry(rng.Uniform(-15, 15) * kDeg) *
                               Rz(rng.Uniform(-10, 10) * kDeg);

  const HandModel model(HandSpec::Default(), o.side);
  const auto open = HandModel::OpenPalmPose(Eigen::Vector3d::Zero(), o.side);
  const Eigen::Matrix3d base =
      tilt * Eigen::Quaterniond(open[3], open[4], open[5], open[6]).normalized().toRotationMatrix();
  std::array<double, kHandParams> at_origin{};
  at_origin[3] = 1.0;
  // The wrist in the hand frame: wrist rotations pivot about it.
  const Eigen::Vector3d wrist_in_hand = model.Keypoints(at_origin)[0];
  const Eigen::Vector3d centre(0, 0, o.distance_mm);
  const Eigen::Vector3d rest_wrist = centre + base * wrist_in_hand;
  const Eigen::Isometry3d cam_from_stage = StageFromCam(o).inverse();

  std::vector<std::vector<double>> out(o.frames, std::vector<double>(kHandParams));
  constexpr double kBlendS = 0.6;
  for (int i = 0; i < o.frames; ++i) {
    const double t = i / o.fps;
    size_t k = 0;
    while (k + 1 < segments.size() && segments[k + 1].start_s <= t) ++k;
    Controls c = Evaluate(segments[k].motion, t, draw);
    if (k > 0 && t - segments[k].start_s < kBlendS) {
      const double u = (t - segments[k].start_s) / kBlendS;
      c = Blend(Evaluate(segments[k - 1].motion, t, draw), c, u * u * (3 - 2 * u));
    }
    const auto sine = [&](double hz, int j) { return std::sin(2 * kPi * (hz * t + drift_phase[j])); };
    c.offset_mm += Eigen::Vector3d(15 * sine(0.07, 0), 10 * sine(0.11, 1), 20 * sine(0.05, 2));
    c.flexion += 5 * sine(0.09, 3);
    c.deviation += 4 * sine(0.06, 4);

    const Eigen::Matrix3d r =
        base * Ry(c.pronation * kDeg) * Rx(c.flexion * kDeg) * Rz(c.deviation * kDeg);
    const Eigen::Vector3d palm = rest_wrist + c.offset_mm - r * wrist_in_hand;
    const Eigen::Vector3d palm_in_cam = cam_from_stage * palm;
    const Eigen::Quaterniond q(cam_from_stage.linear() * r);
    auto& p = out[i];
    p[0] = palm_in_cam.x();
    p[1] = palm_in_cam.y();
    p[2] = palm_in_cam.z();
    p[3] = q.w();
    p[4] = q.x();
    p[5] = q.y();
    p[6] = q.z();
    for (int digit = 0; digit < kNumDigits; ++digit) {
      for (int j = 0; j < 4; ++j) {
        const double lo = kHandAngleBoundsDeg[digit][j][0], hi = kHandAngleBoundsDeg[digit][j][1];
        p[DigitParam(digit) + j] = std::clamp(c.fingers[4 * digit + j], lo, hi) * kDeg;
      }
    }
  }
  return out;
}

SequenceSynthesizer::SequenceSynthesizer(const SynthOptions& o) : options_(o) {
  params_ = SynthesizeMotion(o);  // validates
  if (o.hands == 2) {
    models_ = {HandModel(HandSpec::Default(), Side::kLeft), HandModel(HandSpec::Default(), Side::kRight)};
  } else {
    models_ = {HandModel(HandSpec::Default(), o.side)};
  }
  for (size_t h = 0; h < models_.size(); ++h) {
    decoders_.emplace_back(models_[h], static_cast<std::uint8_t>(1 + h * kHandPrimitives));
  }
  camera_.intrinsics = o.intrinsics;
  std::vector<Primitive> statics;
  if (o.scene == SynthScene::kPerson) person_ = DrawPerson(o, models_, params_[0], StageFromCam(o), &statics);
  // Frame seeds come after the motion's draws, from a stream of their own.
  Rng rng(o.seed ^ 0x5EED5EED5EED5EEDULL);
  frame_seeds_.resize(o.frames);
  for (std::uint64_t& s : frame_seeds_) s = rng.NextU64();

  // The static scene: intersect each pixel's ray with the wall and the desk (one-sided planes,
  // drawn only from their front, so a camera behind the wall still sees the hand).
  const Intrinsics& k = o.intrinsics;
  background_depth_mm_ = Image<float>(k.width, k.height, 0.0f);
  background_rgb_ = Image<Rgb8>(k.width, k.height);
  const Eigen::Isometry3d stage_from_cam = StageFromCam(o);
  const Eigen::Vector3d origin = stage_from_cam.translation();
  const double wall_z = o.scene == SynthScene::kPerson ? person_.wall_depth_mm : o.distance_mm + kWallBehindMm;
  const std::uint64_t salt = Mix64(o.seed);
  for (int y = 0; y < k.height; ++y) {
    for (int x = 0; x < k.width; ++x) {
      const Eigen::Vector3d dir = stage_from_cam.linear() * Eigen::Vector3d((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      double depth = 0;
      Rgb8 color{38, 40, 44};  // nothing: a dark, distant room
      if (o.scene == SynthScene::kWallAndDesk || o.scene == SynthScene::kPerson) {
        if (origin.z() < wall_z && dir.z() > 0) {
          const double s = (wall_z - origin.z()) / dir.z();
          const Eigen::Vector3d p = origin + s * dir;
          if (std::abs(p.x()) < 3000 && std::abs(p.y()) < 3000) {
            depth = s;
            const double tex = 1 + 0.07 * ValueNoise(p.x() / 90, p.y() / 90, salt) +
                               0.03 * ValueNoise(p.x() / 13, p.y() / 13, salt + 1);
            color = Scaled({112, 124, 146}, tex);
          }
        }
        if (o.scene == SynthScene::kWallAndDesk && origin.y() < kDeskBelowMm && dir.y() > 0) {
          const double s = (kDeskBelowMm - origin.y()) / dir.y();
          const Eigen::Vector3d p = origin + s * dir;
          if ((depth == 0 || s < depth) && std::abs(p.x()) < 900 && p.z() > o.distance_mm - 100 &&
              p.z() < wall_z) {
            depth = s;
            const double tex = 0.95 + 0.08 * ValueNoise(p.x() / 300, p.z() / 8, salt + 2);
            color = Scaled({82, 84, 90}, tex);
          }
        }
      }
      background_depth_mm_(x, y) = static_cast<float>(depth);
      background_rgb_(x, y) = Scaled(color, Vignette(x, y, k));
    }
  }
  if (o.scene == SynthScene::kPerson) RenderPersonBackground(statics);
}

void SequenceSynthesizer::RenderPersonBackground(std::span<const Primitive> statics) {
  const Intrinsics& k = options_.intrinsics;
  const int w = k.width, h = k.height;
  background_entities_ = Image<std::uint8_t>(w, h, 0);
  std::vector<std::uint32_t> keys(static_cast<size_t>(w) * h);
  RenderTile(statics, camera_, keys);
  Image<float> depth = background_depth_mm_;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t key = keys[static_cast<size_t>(y) * w + x];
      const float bg = background_depth_mm_(x, y);
      if (bg > 0) background_entities_(x, y) = static_cast<std::uint8_t>(SceneEntity::kWall);
      if (key == kBackgroundKey) continue;
      const float z = KeyDepth(key);
      if (bg == 0 || z < bg) {
        depth(x, y) = z;
        background_entities_(x, y) = static_cast<std::uint8_t>(EntityOfLabel(KeyLabel(key)));
      }
    }
  }
  const Rgb8 tone = SkinToneColor(options_.skin_tone);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto e = static_cast<SceneEntity>(background_entities_(x, y));
      if (e == SceneEntity::kWall || e == SceneEntity::kNothing) continue;
      const Rgb8 base = IsSkinEntity(e) ? tone : e == SceneEntity::kHair ? person_.hair : person_.clothing;
      const double lambert = LambertAt(depth, background_entities_, camera_, x, y);
      background_rgb_(x, y) = Scaled(base, (0.45 + 0.55 * lambert) * Vignette(x, y, k));
    }
  }
  background_depth_mm_ = std::move(depth);
}

SynthFrame SequenceSynthesizer::Render(int i) const {
  SynthFrame frame;
  SynthScratch scratch;
  Render(i, &frame, &scratch);
  return frame;
}

void SequenceSynthesizer::Render(int i, SynthFrame* frame, SynthScratch* scratch) const {
  const SynthOptions& o = options_;
  const Intrinsics& k = o.intrinsics;
  const int w = k.width, h = k.height;
  // Both hands in one primitive list, so the renderer resolves their mutual occlusions.
  std::array<Primitive, 2 * (kHandPrimitives + kArmPrimitives)> prims;
  const std::span<const double> params = params_.at(i);
  const int shown = o.show_hands ? num_hands() : 0;
  for (int hand = 0; hand < shown; ++hand) {
    decoders_[hand].Decode(params.subspan(hand * kHandParams, kHandParams),
                           std::span(prims).subspan(hand * kHandPrimitives, kHandPrimitives));
  }
  int num_prims = shown * kHandPrimitives;
  const bool person = o.scene == SynthScene::kPerson;
  if (person && o.show_hands) num_prims += MakeArms(person_, models_, params, std::span(prims).subspan(num_prims));
  std::vector<std::uint32_t>& keys = scratch->keys;
  keys.resize(static_cast<size_t>(w) * h);
  RenderTile(std::span<const Primitive>(prims.data(), num_prims), camera_, keys);

  // Same-size assignments below reuse the buffers of *frame and *scratch.
  SynthFrame& f = *frame;
  f.clean_depth_mm = background_depth_mm_;
  Reset(&f.hand_mask, w, h);
  Image<std::uint8_t>& labels = scratch->labels;
  Reset(&labels, w, h);
  if (person) {
    f.scene_labels = background_entities_;
  } else {
    f.scene_labels = Image<std::uint8_t>();
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t key = keys[static_cast<size_t>(y) * w + x];
      if (key == kBackgroundKey) continue;
      const float z = KeyDepth(key);
      const float bg = background_depth_mm_(x, y);
      if (bg == 0 || z < bg) {
        f.clean_depth_mm(x, y) = z;
        const std::uint8_t label = KeyLabel(key);
        labels(x, y) = label;
        f.hand_mask(x, y) = label <= kHandPrimitives ? 1 : label <= 2 * kHandPrimitives ? 2 : 0;
        if (person) f.scene_labels(x, y) = static_cast<std::uint8_t>(EntityOfLabel(label));
      }
    }
  }
  const Image<float>& clean = f.clean_depth_mm;
  Rng rng(frame_seeds_[i]);
  // Sensor effects added after the first release draw from a stream of their own, so the
  // default sensor's frames stay bit for bit as they were.
  Rng extra_rng(frame_seeds_[i] ^ 0xC1A55E7EC1A55E7EULL);

  // Depth: noise, then the losses computed from the clean scene, then quantisation and range.
  f.depth_mm = clean;
  if (o.depth_noise_mm > 0) {
    for (float& z : f.depth_mm.pixels()) {
      if (z > 0) z += static_cast<float>(o.depth_noise_mm * rng.Normal());
    }
  }
  const double fb = k.fx * o.baseline_mm;  // disparity (px) = fb / z
  Image<std::uint8_t>& lost = scratch->lost;
  Reset(&lost, w, h);
  if (o.projector_shadows) {
    // The projector sits at +x: a point is hidden from it when a point to its right on the same
    // row maps to a smaller projector column u - fb / z.
    for (int y = 0; y < h; ++y) {
      double min_column = 1e300;
      for (int x = w - 1; x >= 0; --x) {
        const float z = clean(x, y);
        if (z <= 0) continue;
        const double column = x - fb / z;
        if (column > min_column) lost(x, y) = 1;
        min_column = std::min(min_column, column);
      }
    }
  }
  if (o.silhouette_band_px > 0) {
    Image<std::uint8_t>& edge = scratch->edge;
    Reset(&edge, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float z = clean(x, y);
        if (z <= 0) continue;
        const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int n = 0; n < 4; ++n) {
          if (nx[n] < 0 || ny[n] < 0 || nx[n] >= w || ny[n] >= h) continue;
          const float zn = clean(nx[n], ny[n]);
          if (zn <= 0 || std::abs(zn - z) > kDepthEdgeMm) edge(x, y) = 1;
        }
      }
    }
    const int r = o.silhouette_band_px - 1;
    // A probabilistic band is drawn into `band` first, so each pixel is decided once.
    const bool all = o.silhouette_drop_probability >= 1.0;
    Image<std::uint8_t>& band = all ? lost : scratch->band;
    if (!all) Reset(&band, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (!edge(x, y)) continue;
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) band(xx, yy) = 1;
      }
    }
    if (!all) {
      for (size_t p = 0; p < band.pixels().size(); ++p) {
        if (band.pixels()[p] && extra_rng.Uniform() < o.silhouette_drop_probability) lost.pixels()[p] = 1;
      }
    }
  }
  if (o.grazing_angle_deg > 0) MarkGrazingLosses(clean, camera_, o.grazing_angle_deg, extra_rng, &lost);
  if (o.holes_per_frame > 0) {
    // Poisson count by inversion (Knuth), then discs at uniform positions.
    const double limit = std::exp(-o.holes_per_frame);
    int holes = 0;
    for (double prod = extra_rng.Uniform(); prod > limit && holes < 100000; prod *= extra_rng.Uniform()) ++holes;
    for (int n = 0; n < holes; ++n) {
      const int cx = static_cast<int>(extra_rng.UniformInt(w)), cy = static_cast<int>(extra_rng.UniformInt(h));
      const int r = 1 + static_cast<int>(extra_rng.UniformInt(4));
      for (int yy = std::max(0, cy - r); yy <= std::min(h - 1, cy + r); ++yy)
        for (int xx = std::max(0, cx - r); xx <= std::min(w - 1, cx + r); ++xx)
          if ((xx - cx) * (xx - cx) + (yy - cy) * (yy - cy) <= r * r) lost(xx, yy) = 1;
    }
  }
  const double dropout = o.dropout_pct / 100.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float& z = f.depth_mm(x, y);
      const bool drop = dropout > 0 && rng.Uniform() < dropout;
      if (lost(x, y) || drop || z <= 0) {
        z = 0;
        continue;
      }
      if (o.disparity_step_px > 0) {
        const double d = std::round(fb / z / o.disparity_step_px) * o.disparity_step_px;
        z = d > 0 ? static_cast<float>(fb / d) : 0.0f;
      }
      if (z < o.min_range_mm || z > o.max_range_mm) z = 0;
    }
  }

  // Colour: the background, the shaded hand, skin flips, sensor noise.
  f.rgb = background_rgb_;
  const Rgb8 tone = SkinToneColor(o.skin_tone);
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.3, -0.7, -0.65).normalized();
  auto point = [&](int x, int y) { return camera_.Unproject(x, y, clean(x, y)); };
  auto same_surface = [&](int x, int y, float z) {
    return x >= 0 && y >= 0 && x < w && y < h && f.hand_mask(x, y) && std::abs(clean(x, y) - z) < 15;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!f.hand_mask(x, y)) continue;
      const float z = clean(x, y);
      // Normal from the neighbours on the same surface (central differences where possible).
      const int xl = same_surface(x - 1, y, z) ? x - 1 : x, xr = same_surface(x + 1, y, z) ? x + 1 : x;
      const int yu = same_surface(x, y - 1, z) ? y - 1 : y, yd = same_surface(x, y + 1, z) ? y + 1 : y;
      double lambert = 0.8;
      if (xl != xr && yu != yd) {
        Eigen::Vector3d n = (point(xr, y) - point(xl, y)).cross(point(x, yd) - point(x, yu));
        if (n.z() > 0) n = -n;  // towards the camera
        lambert = std::max(0.0, n.normalized().dot(to_light));
      }
      const double tint = 1 + 0.03 * std::sin(1.7 * labels(x, y));
      f.rgb(x, y) = Scaled(tone, (0.45 + 0.55 * lambert) * tint * Vignette(x, y, k));
    }
  }
  if (person) {  // the arms
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t label = labels(x, y);
        if (label == 0 || f.hand_mask(x, y)) continue;
        const SceneEntity e = EntityOfLabel(label);
        const Rgb8 base = IsSkinEntity(e) ? tone : person_.clothing;
        f.rgb(x, y) = Scaled(base, (0.45 + 0.55 * LambertAt(clean, f.scene_labels, camera_, x, y)) * Vignette(x, y, k));
      }
    }
  }
  const double flip = o.skin_flip_pct / 100.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      Rgb8& c = f.rgb(x, y);
      if (flip > 0 && rng.Uniform() < flip) {
        c = f.hand_mask(x, y) ? background_rgb_(x, y) : Scaled(tone, rng.Uniform(0.5, 1.0));
      }
      if (o.color_noise > 0) {
        for (int ch = 0; ch < 3; ++ch) c[ch] = ToByte(c[ch] + o.color_noise * QuickNormal(rng));
      }
    }
  }
}

std::string SynthSummary::Report() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "wrote: %s\nframes: %d\nsize: %dx%d\nmean_hand_pixels: %.0f\n"
                "hand_pixels_without_depth_pct: %.1f\nseconds: %.2f\nframes_per_second: %.1f",
                dir.c_str(), frames, width, height, mean_hand_pixels, missing_depth_pct, seconds,
                seconds > 0 ? frames / seconds : 0.0);
  return buf;
}

SynthSummary WriteSynthSequence(const std::string& dir, const SynthOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const SequenceSynthesizer synth(o);
  WriteSequenceCamera(dir, o.intrinsics, o.depth_scale_mm);
  // Replace an earlier sequence in the folder: stale frames would outnumber the ground truth.
  for (const char* sub : {"depth", "color", "mask", "label"}) {
    const fs::path p = fs::path(dir) / sub;
    if (!fs::is_directory(p)) continue;
    for (const fs::directory_entry& e : fs::directory_iterator(p)) {
      const std::string name = e.path().filename().string();
      if (name.size() == 10 && name.ends_with(".png")) fs::remove(e.path());
    }
  }
  if (o.write_masks) fs::create_directories(fs::path(dir) / "mask");
  const bool labels = o.scene == SynthScene::kPerson && o.write_masks;
  if (labels) fs::create_directories(fs::path(dir) / "label");

  std::vector<std::int64_t> hand_pixels(o.frames, 0), missing(o.frames, 0);
  ThreadTeam team(o.threads);
  std::vector<SynthFrame> frames(team.num_threads());
  std::vector<SynthScratch> scratch(team.num_threads());
  team.ParallelFor(o.frames, 1, [&](int begin, int end, int slot) {
    for (int i = begin; i < end; ++i) {
      SynthFrame& f = frames[slot];
      synth.Render(i, &f, &scratch[slot]);
      for (size_t p = 0; p < f.hand_mask.pixels().size(); ++p) {
        if (!f.hand_mask.pixels()[p]) continue;
        ++hand_pixels[i];
        missing[i] += f.depth_mm.pixels()[p] == 0;
      }
      SequenceFrame frame;
      frame.index = i;
      std::swap(frame.depth_mm, f.depth_mm);
      std::swap(frame.rgb, f.rgb);
      WriteSequenceFrame(dir, frame, o.depth_scale_mm);
      std::swap(frame.depth_mm, f.depth_mm);  // hand the buffers back for the next frame
      std::swap(frame.rgb, f.rgb);
      if (o.write_masks) WriteMaskPng(SequenceFramePath(dir, "mask", i), f.hand_mask);
      if (labels) WriteLabelValuesPng(SequenceFramePath(dir, "label", i), f.scene_labels);
    }
  });
  PoseRecordWriter gt((fs::path(dir) / "groundtruth.jsonl").string());
  for (int i = 0; i < o.frames; ++i) {
    if (!o.show_hands) {
      PoseRecord none;
      none.frame = i;
      none.status = "no_hand";
      gt.Write(none);
      continue;
    }
    gt.Write(o.hands == 2 ? MakePoseRecord(i, synth.models(), synth.params(i))
                          : MakePoseRecord(i, synth.model(), synth.params(i)));
  }
  gt.Commit();

  SynthSummary s;
  s.dir = dir;
  s.frames = o.frames;
  s.width = o.intrinsics.width;
  s.height = o.intrinsics.height;
  std::int64_t total = 0, lost = 0;
  for (int i = 0; i < o.frames; ++i) {
    total += hand_pixels[i];
    lost += missing[i];
  }
  s.mean_hand_pixels = static_cast<double>(total) / o.frames;
  s.missing_depth_pct = total > 0 ? 100.0 * lost / total : 0.0;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace mbtrack
