#include "mbtrack/physics/ball_observations.h"

#include <cmath>
#include <sstream>

namespace mbtrack {
namespace {

// Shared checks of a time series of `values` rows; `row_finite(i)` tells whether row i's
// values are finite. Rows are reported 1-based, as in a CSV after its header.
template <typename FiniteFn>
std::string ValidateSeries(const std::vector<double>& times, size_t values, FiniteFn row_finite) {
  std::ostringstream s;
  if (times.size() != values) {
    s << times.size() << " times but " << values << " values";
    return s.str();
  }
  if (times.size() < 2) {
    s << "needs at least 2 samples, got " << times.size();
    return s.str();
  }
  for (size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i]) || !row_finite(i)) {
      s << "row " << i + 1 << " has a value that is not a finite number";
      return s.str();
    }
    if (i > 0 && times[i] <= times[i - 1]) {
      s << "time must increase strictly, but row " << i + 1 << " has t = " << times[i] << " after t = " << times[i - 1];
      return s.str();
    }
  }
  return {};
}

}  // namespace

std::string BallCamera::Validate() const {
  if (auto msg = camera.Validate(); !msg.empty()) return msg;
  if (!std::isfinite(fps) || fps <= 0) return "fps must be positive, got " + std::to_string(fps);
  if (!std::isfinite(phase_s)) return "phase_s must be finite";
  return {};
}

std::string BallObservations3d::Validate() const {
  return ValidateSeries(times_s, positions_m.size(), [&](size_t i) { return positions_m[i].allFinite(); });
}

std::string BallObservations2d::Validate() const {
  if (camera < 0) return "camera index must be >= 0, got " + std::to_string(camera);
  return ValidateSeries(times_s, pixels.size(), [&](size_t i) { return pixels[i].allFinite(); });
}

}  // namespace mbtrack
