#include "mbtrack/physics/ball_model.h"

#include <cmath>
#include <sstream>

namespace mbtrack {
namespace {

bool Finite(double v) { return std::isfinite(v); }

std::string Describe(const char* name, double value, const char* expected) {
  std::ostringstream s;
  s << name << " must be " << expected << ", got " << value;
  return s.str();
}

}  // namespace

std::string BallWorld::Validate() const {
  if (!Finite(gravity_m_s2) || gravity_m_s2 < 0) {
    return Describe("gravity_m_s2", gravity_m_s2, "finite and >= 0");
  }
  if (!Finite(radius_m) || radius_m <= 0) return Describe("radius_m", radius_m, "positive");
  if (!Finite(step_s) || step_s <= 0 || step_s > 0.1) {
    return Describe("step_s", step_s, "in (0, 0.1]");
  }
  if (!Finite(rest_speed_m_s) || rest_speed_m_s < 0) {
    return Describe("rest_speed_m_s", rest_speed_m_s, "finite and >= 0");
  }
  if (!Finite(table_z_m)) return Describe("table_z_m", table_z_m, "finite");
  for (int a = 0; a < 2; ++a) {
    // Infinite edges are allowed (an unbounded table), NaN and empty ranges are not.
    if (std::isnan(table_min_xy_m[a]) || std::isnan(table_max_xy_m[a]) || !(table_min_xy_m[a] < table_max_xy_m[a])) {
      return std::string("table extent must satisfy min < max in ") + (a == 0 ? "x" : "y");
    }
  }
  return {};
}

std::string BallScene::Validate() const {
  if (!Finite(mass_kg) || mass_kg <= 0) return Describe("mass_kg", mass_kg, "positive");
  if (!Finite(inertia_kg_m2) || inertia_kg_m2 <= 0) {
    return Describe("inertia_kg_m2", inertia_kg_m2, "positive");
  }
  if (!Finite(restitution) || restitution < 0 || restitution > 1) {
    return Describe("restitution", restitution, "in [0, 1]");
  }
  if (!Finite(friction) || friction < -1 || friction > 1) {
    return Describe("friction", friction, "in [-1, 1]");
  }
  if (!Finite(linear_damping_per_s) || linear_damping_per_s < 0) {
    return Describe("linear_damping_per_s", linear_damping_per_s, "finite and >= 0");
  }
  if (!Finite(angular_damping_per_s) || angular_damping_per_s < 0) {
    return Describe("angular_damping_per_s", angular_damping_per_s, "finite and >= 0");
  }
  if (!Finite(magnus_kg)) return Describe("magnus_kg", magnus_kg, "finite");
  return {};
}

std::string BallParams::Validate() const {
  if (auto msg = scene.Validate(); !msg.empty()) return msg;
  if (!initial.position_m.allFinite() || !initial.velocity_m_s.allFinite() ||
      !initial.angular_velocity_rad_s.allFinite()) {
    return "initial position, velocity and angular velocity must be finite";
  }
  if (!Finite(start_time_s)) return Describe("start_time_s", start_time_s, "finite");
  return {};
}

void ApplyBounce(const BallWorld& world, const BallScene& scene, BallState* state) {
  const double r = world.radius_m;
  Eigen::Vector3d& u = state->velocity_m_s;
  Eigen::Vector3d& w = state->angular_velocity_rad_s;
  // Horizontal velocity of the contact point c = (0, 0, -r) relative to the centre: u + w × c.
  const double vx = u.x() - r * w.y();
  const double vy = u.y() + r * w.x();
  // The impulse J that scales it by α acts on the effective mass 1 / (1/m + r²/I) of the contact.
  const double m = scene.mass_kg;
  const double effective_mass = 1.0 / (1.0 / m + r * r / scene.inertia_kg_m2);
  const double jx = effective_mass * (scene.friction - 1.0) * vx;
  const double jy = effective_mass * (scene.friction - 1.0) * vy;
  u.x() += jx / m;
  u.y() += jy / m;
  // Angular impulse c × J = (r J_y, -r J_x, 0); the spin about the vertical is untouched.
  w.x() += r * jy / scene.inertia_kg_m2;
  w.y() -= r * jx / scene.inertia_kg_m2;
  u.z() = -scene.restitution * u.z();
}

Eigen::Vector3d ObservableSpin(const BallState& state) {
  const double speed = state.velocity_m_s.norm();
  if (!(speed > 0)) return state.angular_velocity_rad_s;
  const Eigen::Vector3d d = state.velocity_m_s / speed;
  return state.angular_velocity_rad_s - d.dot(state.angular_velocity_rad_s) * d;
}

double KineticEnergy(const BallScene& scene, const BallState& state) {
  return 0.5 * scene.mass_kg * state.velocity_m_s.squaredNorm() +
         0.5 * scene.inertia_kg_m2 * state.angular_velocity_rad_s.squaredNorm();
}

}  // namespace mbtrack
