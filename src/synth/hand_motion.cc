// Motion choreography: one- and two-hand motions over time, and the per-frame hand parameters
// of a sequence (SynthesizeMotion).
#include "mbtrack/synth/hand_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "mbtrack/core/random.h"
#include "mbtrack/objective/hand_priors.h"
#include "mbtrack/synth/sequence_synthesizer.h"
#include "synth_internal.h"

namespace mbtrack {
using namespace synth_internal;
namespace {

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
double Pulse(double t, double period_s, double phase) { return 0.5 - 0.5 * std::cos(2 * kPi * (t / period_s + phase)); }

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
  Eigen::Vector3d palm_mm = Eigen::Vector3d::Zero();             // palm centre, from the pair centre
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
PairPose EvaluatePair(HandMotion m, double t, double period_s, const PairDraw& d, const HandModel& right_model) {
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
        hp.rotation =
            Eigen::Quaterniond(Ry(side * 10 * u * kDeg) * Rz(-side * 8 * a * sine(0.4, 1) * kDeg)) * hp.rotation;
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
      const Eigen::Vector3d tip =
          left_target.palm_mm + 8 * palmar + 12 * g * (std::cos(circle) * along_x + std::sin(circle) * along_y);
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
double PairPeriodS(HandMotion m) { return m == HandMotion::kCrossing ? 3.4 : m == HandMotion::kOneInFront ? 3.6 : 4.0; }

using PairParams = std::array<std::array<double, kHandParams>, 2>;

double PairInterpenetrationMm(const std::array<HandModel, 2>& models, const PairParams& p) {
  return HandInterpenetrationMm(models[0].ComputeCollisionSpheres(p[0]), models[1].ComputeCollisionSpheres(p[1]));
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
  static constexpr HandMotion kPairMotions[] = {HandMotion::kCrossing, HandMotion::kOneInFront, HandMotion::kClasping,
                                                HandMotion::kInterleaved, HandMotion::kPalmTouch};
  const std::vector<Segment> segments = o.motion == HandMotion::kInteraction
                                            ? Schedule(duration_s, kPairMotions, rng)
                                            : std::vector<Segment>{{o.motion, 0.0, PairPeriodS(o.motion) / draw.speed}};
  std::array<double, 6> drift_phase;
  for (double& p : drift_phase) p = rng.Uniform();
  const Eigen::Matrix3d tilt =
      Rx(rng.Uniform(-8, 8) * kDeg) * Ry(rng.Uniform(-12, 12) * kDeg) * Rz(rng.Uniform(-5, 5) * kDeg);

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

}  // namespace

Eigen::Isometry3d synth_internal::StageFromCam(const SynthOptions& o) {
  const Eigen::Vector3d c(0, 0, o.distance_mm);
  const Eigen::Matrix3d r = Ry(-o.view_azimuth_deg * kDeg) * Rx(-o.view_elevation_deg * kDeg);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = c - r * c;
  return t;
}

const char* HandMotionName(HandMotion motion) {
  switch (motion) {
    case HandMotion::kWaving:
      return "waving";
    case HandMotion::kPalmRotation:
      return "palm_rotation";
    case HandMotion::kFingers:
      return "fingers";
    case HandMotion::kGrasp:
      return "grasp";
    case HandMotion::kEveryday:
      return "everyday";
    case HandMotion::kCrossing:
      return "crossing";
    case HandMotion::kOneInFront:
      return "one_in_front";
    case HandMotion::kClasping:
      return "clasping";
    case HandMotion::kInterleaved:
      return "interleaved_fingers";
    case HandMotion::kPalmTouch:
      return "palm_touch";
    case HandMotion::kInteraction:
      return "interaction";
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

std::vector<std::vector<double>> SynthesizeMotion(const SynthOptions& o) {
  if (auto msg = o.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (o.hands == 2) return SynthesizePair(o);
  Rng rng(o.seed);
  MotionDraw draw;
  for (double& p : draw.phase) p = rng.Uniform();
  draw.amplitude = rng.Uniform(0.85, 1.15);
  draw.speed = rng.Uniform(0.85, 1.15);
  const double duration_s = o.frames / o.fps;
  static constexpr HandMotion kOneHandMotions[] = {HandMotion::kWaving, HandMotion::kPalmRotation, HandMotion::kFingers,
                                                   HandMotion::kGrasp};
  const std::vector<Segment> segments = o.motion == HandMotion::kEveryday ? Schedule(duration_s, kOneHandMotions, rng)
                                                                          : std::vector<Segment>{{o.motion, 0.0, 0.0}};
  // A slow drift of the whole hand and a per-sequence tilt, so no two seeds look alike.
  std::array<double, 6> drift_phase;
  for (double& p : drift_phase) p = rng.Uniform();
  const Eigen::Matrix3d tilt =
      Rx(rng.Uniform(-10, 10) * kDeg) * Ry(rng.Uniform(-15, 15) * kDeg) * Rz(rng.Uniform(-10, 10) * kDeg);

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

    const Eigen::Matrix3d r = base * Ry(c.pronation * kDeg) * Rx(c.flexion * kDeg) * Rz(c.deviation * kDeg);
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

}  // namespace mbtrack
