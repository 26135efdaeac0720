// The bouncing-ball model of attachment D (Kyriazis et al., BMVC 2011): the world a ball flies
// in, its scene properties, its state and the parameter vector of one simulated throw.
//
// Units: metres, seconds, kilograms, radians. The table frame has z up and the table plane at
// z = BallWorld::table_z_m (0 by default); the ball's centre touches the table at
// z = table_z_m + radius. The table is unbounded by default (the paper's plane) or a rectangle
// in x, y: a ball outside it falls past the plane. (The hand trackers work in millimetres;
// nothing here shares geometry with them.)
//
// Flight (Sec. 3.1): gravity, linear damping du/dt = -d_l u, angular damping dω/dt = -d_a ω and
// the Magnus force K (u × ω), written exactly as in the paper. With this sign a physical ball in
// air has K < 0 (back-spin lifts); K is fitted with either sign.
//
// Bounce (Eq. 2): the vertical velocity scales by -β, the spin about the vertical is unchanged,
// the horizontal velocity of the contact point scales by α (α = 1 glass ball, no friction;
// α = -1 super ball) and the one tangential impulse J that does it changes the linear momentum by
// J and the angular momentum by r × J (r = contact point - centre). The paper's Eq. 2 writes
// the momentum balance with the contact velocity v in place of u; taken literally that creates
// energy (a sliding ball with α = 0 would speed up), so we read it as the impulse balance above,
// which is what its text says ("the impulse which changes the horizontal linear momentum is also
// the negative impulse that changes the horizontal angular momentum").
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <string>

namespace mbtrack {

/// The world a throw happens in and how it is simulated; shared by every hypothesis.
struct BallWorld {
  double gravity_m_s2 = 9.81;  // Along -z.
  double radius_m = 0.02;      // Table-tennis ball (40 mm).
  double step_s = 0.005;       // Fixed integration step (RK4); bounces are exact events inside it.
  /// A bounce that leaves the table slower than this (vertical, m/s) ends the bouncing: the ball
  /// then rolls or slides on the table (vertical motion stopped), which avoids the endless
  /// sequence of ever smaller bounces of an ideal model.
  double rest_speed_m_s = 0.05;
  /// Height of the table plane (m). Real recordings do not always put it at 0 (the data's own
  /// frame), so fits can estimate it from the bounces (EstimateBallTable, ball_table.h).
  double table_z_m = 0.0;
  /// The table's extent (m, table frame): a ball whose centre is outside [min, max] in x or y
  /// does not bounce on the plane (it misses the table). Unbounded by default.
  Eigen::Vector2d table_min_xy_m{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  Eigen::Vector2d table_max_xy_m{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};

  /// Height of the ball's centre when it touches the table.
  double ContactZ() const { return table_z_m + radius_m; }
  /// True when a ball centred at (x, y) is above the table (edges included).
  bool OverTable(double x, double y) const {
    return x >= table_min_xy_m.x() && x <= table_max_xy_m.x() && y >= table_min_xy_m.y() && y <= table_max_xy_m.y();
  }
  /// True when the table has finite edges.
  bool TableBounded() const { return table_min_xy_m.allFinite() || table_max_xy_m.allFinite(); }

  /// Empty when valid, else a message naming the field.
  std::string Validate() const;
};

/// Scene properties (m, I, β, α, d_l, d_a, K) of the paper's parameter vector.
struct BallScene {
  double mass_kg = 0.0027;
  double inertia_kg_m2 = 2.0 / 3.0 * 0.0027 * 0.02 * 0.02;  // Thin spherical shell.
  double restitution = 0.9;                                 // β in [0, 1].
  double friction = 0.0;                                    // α in [-1, 1].
  double linear_damping_per_s = 0.3;                        // d_l >= 0.
  double angular_damping_per_s = 0.3;                       // d_a >= 0.
  double magnus_kg = -1.0e-5;                               // K: Magnus force = K (u × ω) in newtons.

  /// Empty when valid, else a message naming the field.
  std::string Validate() const;
};

/// Position, linear and angular velocity of the ball's centre (table frame).
struct BallState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();
};

/// One simulated experiment: scene properties and the initial state at start_time_s.
struct BallParams {
  BallScene scene;
  BallState initial;
  double start_time_s = 0.0;

  /// Empty when valid (finite state, valid scene), else a message.
  std::string Validate() const;
};

/// Applies the bounce of Eq. 2 to a ball touching the table (velocity_m_s.z() < 0): the vertical
/// velocity becomes -β u_z, and α scales the contact point's horizontal velocity. Position is
/// unchanged.
void ApplyBounce(const BallWorld& world, const BallScene& scene, BallState* state);

/// The part of the spin that the flight shows: the component of ω perpendicular to the
/// velocity (the Magnus force K (u × ω) does not depend on the rest). Zero velocity: all of ω.
Eigen::Vector3d ObservableSpin(const BallState& state);

/// Kinetic energy (translational + rotational, J) of `state`.
double KineticEnergy(const BallScene& scene, const BallState& state);

}  // namespace mbtrack
