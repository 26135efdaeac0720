#include "mbtrack/experiments/ball_fit_presets.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "mbtrack/physics/ball_table.h"

namespace mbtrack {

using Eigen::Vector3d;

std::vector<double> ParseNumbers(const std::string& text, size_t count, const std::string& option) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string field;
  bool ok = !text.empty();
  while (ok && std::getline(ss, field, ',')) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    ok = !field.empty() && end == field.c_str() + field.size() && std::isfinite(v);
    values.push_back(v);
  }
  if (!ok || values.size() != count) {
    throw std::invalid_argument(option + " must be " + std::to_string(count) + " comma-separated numbers, got '" +
                                text + "'");
  }
  return values;
}

BallObservations3d UntilNonTableImpact(const BallObservations3d& obs, const BallWorld& world, const std::string& path,
                                       std::vector<std::string>* warnings) {
  const int cut = FindNonTableImpact(world, obs);
  if (cut < 0) return obs;
  BallObservations3d kept;
  kept.times_s.assign(obs.times_s.begin(), obs.times_s.begin() + cut + 1);
  kept.positions_m.assign(obs.positions_m.begin(), obs.positions_m.begin() + cut + 1);
  std::ostringstream w;
  w << path << ": the ball hits something that is not the table after t = " << obs.times_s[cut] << " s (observation "
    << cut + 1 << "): the " << obs.times_s.size() - kept.times_s.size() << " observations after it are left out";
  warnings->push_back(w.str());
  return kept;
}

TableChoice ConfigureFit3d(const BallFitCommandOptions& o, BallFileFormat format, const BallObservations3d& obs,
                           const std::string& path, BallFitOptions* fo) {
  const bool real = format != BallFileFormat::kCsv;
  fo->world.radius_m = o.radius_m;
  fo->mass_kg = o.mass_kg;
  fo->air_density_kg_m3 = o.air_density_kg_m3;

  const std::string priors = o.priors.empty() ? (real ? "table-tennis" : "none") : o.priors;
  if (priors != "table-tennis" && priors != "none") {
    throw std::invalid_argument("--priors must be none or table-tennis, got '" + priors + "'");
  }
  if (real) ApplyTableTennisPresets(fo);
  fo->time_limit_s = o.time_limit_s >= 0 ? o.time_limit_s : real ? 2.0 : 10.0;
  if (o.max_spin_rad_s > 0) fo->max_spin_rad_s = o.max_spin_rad_s;
  if (o.magnus_range == "physical") {
    fo->magnus_per_mass_range.reset();
  } else if (!o.magnus_range.empty()) {
    const std::vector<double> k = ParseNumbers(o.magnus_range, 2, "--magnus-range");
    if (!(k[0] <= k[1])) throw std::invalid_argument("--magnus-range must be LO,HI with LO <= HI");
    fo->magnus_per_mass_range = std::make_pair(k[0], k[1]);
  }
  // After the Magnus range: the K/m prior sits in its middle.
  fo->priors = priors == "table-tennis" ? BallTableTennisPriors(*fo) : std::vector<BallFitPrior>{};
  fo->along_flight_spin_sigma_rad_s = priors == "table-tennis" ? 30.0 : 0.0;
  if (o.table_xy_m == "none" || (o.table_xy_m.empty() && !real)) {
    // Unbounded: the defaults.
  } else if (o.table_xy_m.empty()) {
    SetIttfTable(&fo->world);
  } else {
    const std::vector<double> t = ParseNumbers(o.table_xy_m, 4, "--table-xy-m");
    if (!(t[0] < t[1] && t[2] < t[3])) {
      throw std::invalid_argument("--table-xy-m must be XMIN,XMAX,YMIN,YMAX with MIN < MAX");
    }
    fo->world.table_min_xy_m = {t[0], t[2]};
    fo->world.table_max_xy_m = {t[1], t[3]};
  }
  TableChoice choice;
  const std::vector<BallObservedBounce> bounces = FindObservedBounces(fo->world, obs);
  choice.observed_bounces = static_cast<int>(bounces.size());
  const std::optional<double> estimate = EstimateTableZ(fo->world, bounces);
  if (o.table_z_m == "auto" || (o.table_z_m.empty() && real && estimate)) {
    if (!estimate) {
      throw std::invalid_argument(path +
                                  ": no bounce found to estimate the table height from; "
                                  "give --table-z-m");
    }
    fo->world.table_z_m = *estimate;
    choice.source =
        "estimated from " + std::to_string(bounces.size()) + " observed bounce" + (bounces.size() == 1 ? "" : "s");
  } else if (o.table_z_m.empty()) {
    // TT3D's frame puts the table at z = 0; SpinDOE's bounce points have the ball centre near
    // z = 0 (its README), so its table is a radius below.
    fo->world.table_z_m = format == BallFileFormat::kSpindoe ? -o.radius_m : 0.0;
    choice.source = "format default";
  } else {
    fo->world.table_z_m = ParseNumbers(o.table_z_m, 1, "--table-z-m")[0];
    choice.source = "option";
  }
  return choice;
}

}  // namespace mbtrack
