// Where the table is in a real recording: bounces seen in 3D observations and the table
// height they imply. Real frames do not put the table plane at z = 0 (SpinDOE's bounce points
// have the ball centre near z = 0, TT3D's near 0.02 m), so a fit needs the plane's height
// before it can explain a bounce.
//
// A bounce is a minimum of the observed height where the vertical velocity turns from falling
// to rising. Its contact is where the two ballistic arcs on either side meet: each side's
// heights (gravity removed) are fitted with a line over at most `window_s`, and the arcs, which
// share the same -g t²/2 term, meet at one time. The contact height is then the ball centre at
// that time; the table is one radius below it. Spin and drag bend the arcs a little; over the
// few samples of a window (≈ 40 ms) that moves the contact by well under a millimetre.
#pragma once

#include <optional>
#include <vector>

#include "mbtrack/physics/ball_model.h"
#include "mbtrack/physics/ball_observations.h"

namespace mbtrack {

/// A bounce seen in 3D observations.
struct BallObservedBounce {
  int index = 0;                                        // The observation nearest to it (the height minimum).
  double time_s = 0.0;                                  // Where the two arcs meet.
  Eigen::Vector3d contact_m = Eigen::Vector3d::Zero();  // Ball centre at that time.
  double speed_in_m_s = 0.0;                            // Vertical speed before (> 0, falling).
  double speed_out_m_s = 0.0;                           // Vertical speed after (> 0, rising).
};

/// Options of the bounce search.
struct BallBounceSearch {
  double window_s = 0.04;               // Each arc is fitted over at most this long.
  int min_samples = 3;                  // Per arc.
  double min_vertical_speed_m_s = 0.3;  // Both arcs at least this fast (noise is not a bounce).
};

/// Bounces in the observations, in time order. `world` gives gravity.
std::vector<BallObservedBounce> FindObservedBounces(const BallWorld& world, const BallObservations3d& observations,
                                                    const BallBounceSearch& search = {});

/// The table plane's height implied by `bounces`: the median contact height minus the radius,
/// over the bounces within 5 cm of the lowest (a bounce higher up is on something else, e.g. a
/// racket). Empty without bounces.
std::optional<double> EstimateTableZ(const BallWorld& world, const std::vector<BallObservedBounce>& bounces);

}  // namespace mbtrack

namespace mbtrack {

/// Index of the first observation after which the ball no longer flies freely over the table
/// (it hits a net, a wall, a racket, a catcher): where the horizontal velocity, fitted over
/// `window` samples on each side, changes by more than max(min_change_m_s, relative_change x
/// the speed before) while the ball is at least `min_height_m` above the table (a table
/// bounce changes it too, by friction, but at the table; windows across an observed bounce are
/// skipped; searched after the first observed bounce, and the change must last over the next
/// window too). -1 when the whole recording is a free
/// flight. The model explains none of what follows such an impact.
struct BallImpactSearch {
  int window = 4;
  double min_change_m_s = 1.5;
  double relative_change = 0.3;
  double min_height_m = 0.05;
};
int FindNonTableImpact(const BallWorld& world, const BallObservations3d& observations,
                       const BallImpactSearch& search = {});

/// An ITTF table (2.74 x 1.525 m) centred on the origin with its long side along y, as in the
/// TT3D and SpinDOE frames: sets world->table_min_xy_m and table_max_xy_m.
void SetIttfTable(BallWorld* world);

}  // namespace mbtrack
