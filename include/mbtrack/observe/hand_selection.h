// Choosing the hand among the regions of a real scene (issue 9 §1): a person facing the camera
// shows a face, a neck, arms and a torso besides the hand, and the largest skin region is
// usually the face. Candidates are the connected regions of skin (or, without colour, of near
// depth), split where depth jumps, and scored by what a hand is rather than by area: metric
// size from depth (a hand is 70-110 mm wide and 150-220 mm long, a fist ~100 mm; a face is
// 140-160 mm wide, its largest inscribed circle twice a palm's), shape (the palm's inscribed
// circle, solidity, fingers as convexity defects), and being in front of what surrounds it (a
// hand held up has the body or the room behind it; a neck has the chin in front of it). A
// region longer than a hand is an arm: it is cut at the wrist, found from the hand's end (the
// nearer one) where the width profile along the region's principal axis narrows, so the
// forearm does not pull the palm. Missing depth is unknown, never background.
//
// docs/hand_selection.md has the method, the thresholds and how they were chosen, and the
// measured accuracy on synthetic person scenes (`mbtrack synth --scene person`) and real frames.
//
// Thread safety: SelectHandCandidates is a pure function (no shared state; thread-local scratch).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"

namespace mbtrack {

/// How candidates are ordered.
enum class HandSelectionMode {
  kBestScore,  // the most hand-like first
  kNearest,    // user hint: the nearest accepted candidate first (then by score)
};

struct HandSelectionOptions {
  HandSelectionMode mode = HandSelectionMode::kBestScore;
  /// User hint (`--init-box x,y,w,h`, pixels): only pixels inside this box are considered.
  std::optional<std::array<double, 4>> init_box;
  /// Neighbouring pixels further apart in depth than this (mm, at 0.75 m; scaled with depth
  /// beyond that, as the sensor's steps grow) belong to different surfaces.
  double depth_jump_mm = 50.0;
  /// Components with fewer pixels are ignored.
  int min_pixels = 120;
  /// Depth only (no skin mask): a component larger than a hand is reduced to its pixels within
  /// this of its nearest depth (the hand held in front), then split again.
  double near_band_mm = 220.0;
  /// Depth only: surfaces further than this behind the frame's nearest one are not searched.
  double depth_only_max_behind_mm = 1000.0;
  /// Regions longer than this (mm) are arms: cut at the wrist.
  double max_hand_length_mm = 235.0;
  /// The palm centre lies this far behind the palm's visible surface (half the palm's thickness).
  double palm_depth_offset_mm = 12.0;
  /// After a forearm cut the palm centre is placed this far from the wrist towards the hand.
  double wrist_to_palm_mm = 46.0;
  /// Candidates scoring below this are not returned (unless keep_rejected).
  double min_score = 0.35;
  bool keep_rejected = false;
  /// At most this many candidates are analysed and returned (the largest-area components first).
  int max_candidates = 6;

  /// Empty when valid, else a message naming the option.
  std::string Validate() const;
};

/// One candidate region: the hand part's pixels and what made its score.
struct HandCandidate {
  Image<std::uint8_t> mask;                               // 1 on the hand part's pixels (full frame; forearm cut away)
  double box[4] = {0, 0, 0, 0};                           // pixel box u0, v0, u1, v1 of the mask (as HandSegmentation)
  Eigen::Vector3d centroid_mm = Eigen::Vector3d::Zero();  // of the hand part's 3D points
  /// Palm centre estimate (camera frame): after a forearm cut, wrist_to_palm_mm from the wrist
  /// towards the hand part's centroid; else the centre of the hand part's largest inscribed
  /// circle at the surface depth there; both palm_depth_offset_mm behind the surface. Closer to
  /// the true palm centre than the centroid, which the fingers pull away from it.
  Eigen::Vector3d palm_mm = Eigen::Vector3d::Zero();
  /// Where the forearm was cut (the mean of the surface points along the cut), when it was.
  bool has_wrist = false;
  Eigen::Vector3d wrist_mm = Eigen::Vector3d::Zero();
  int pixels = 0;    // of the hand part
  double score = 0;  // 0..1, higher = more hand-like
  bool forearm_cut = false;

  // Features (for reports and tuning; all of the hand part unless said otherwise).
  int region_pixels = 0;        // of the whole connected region, before the cut
  double region_length_mm = 0;  // of the whole region along its principal axis
  double median_depth_mm = 0;
  double length_mm = 0;          // along the principal axis (1 %-99 % of the area)
  double width_mm = 0;           // mean width: area / length
  double area_mm2 = 0;           // visible surface area projected on the image plane
  double palm_radius_mm = 0;     // largest inscribed circle
  double thickness_mm = 0;       // spread off the best-fitting plane (a face's relief is larger)
  double solidity = 0;           // area / convex hull area (image)
  int fingers = 0;               // convexity defects deeper than a finger gap
  double behind_fraction = 0;    // of the surrounding pixels with depth, the share >= 50 mm behind
  double occluder_fraction = 0;  // ... the share >= 30 mm in front (a chin above a neck)
  double border_fraction = 0;    // of the mask's pixels, the share on the image border

  /// "score 0.83 cut 1 z 712 len 171 width 74 area 12650 palm_r 41 solid 0.71 fingers 3 ..."
  std::string Describe() const;
};

/// Candidate hand regions of a frame, best first (HandSelectionMode), each with score >=
/// options.min_score unless keep_rejected. `depth_mm`: the sensor's depth (0 = none); `skin`:
/// optional, same size, nonzero = skin (pass the skin detector's mask with every blob kept,
/// `SkinDetectorOptions::keep_largest_blob = false`, little or no dilation); without it regions
/// come from depth alone. Empty depth gives no candidate. Throws std::invalid_argument for
/// invalid options or mismatched sizes.
std::vector<HandCandidate> SelectHandCandidates(const Image<float>& depth_mm, const Image<std::uint8_t>* skin,
                                                const Camera& camera, const HandSelectionOptions& options);

}  // namespace mbtrack
