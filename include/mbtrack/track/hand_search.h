// Pieces shared by the one- and two-hand trackers: reproducible per-search seeds, quaternion
// normalisation, per-frame perturbation spreads, the PSO set-up of a tracking search and the
// starting orientations of single-frame initialization.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "mbtrack/core/bounds.h"
#include "mbtrack/optimize/particle_swarm.h"

namespace mbtrack {

struct HandTrackerOptions;

/// A seed per (user seed, frame, search) so every search draws its own reproducible stream.
std::uint64_t SearchSeed(std::uint64_t seed, std::int64_t frame, int search);

/// Normalises the quaternion of one hand's 27 parameters in place, canonical sign w >= 0
/// (identity for a degenerate one).
void NormalizeHandQuaternion(std::span<double> hand_params);

/// Per-parameter perturbation spreads of `hands` hands (27 each), the options' spreads x scale.
std::vector<double> HandSpreads(const HandTrackerOptions& options, int hands, double scale);

/// PSO options of a tracking search: the tracker's constants, `generations`, a start population
/// and partial randomization over the finger angles of the hands whose `free` flag is set.
PsoOptions TrackingPso(const HandTrackerOptions& options, int generations, std::uint64_t seed,
                       std::vector<double> initial_population, std::span<const bool> free_hands);

/// Start orientation k of `count` for single-frame initialization: palm towards the camera,
/// then the back of the hand, each turned about the viewing axis in equal steps.
Eigen::Quaterniond InitialOrientation(int k, int count);

/// `bounds` with hand h's 27 parameters fixed at `params` (lower = upper), so a search moves
/// only the other hand while still rendering this one.
void FreezeHand(Bounds* bounds, int hand, std::span<const double> params);

}  // namespace mbtrack
