// mbtrack.ball: fit a bouncing-ball throw (physics/ball_fit.h) to 3D observations given as
// arrays, with the defaults of `mbtrack ball fit` on a t,x,y,z CSV.
#include <cstring>

#include "arrays.h"
#include "bindings.h"
#include "mbtrack/io/ball_files.h"
#include "mbtrack/physics/ball_fit.h"

namespace mbtrack::python {
namespace {

using namespace pybind11::literals;

constexpr int kMinFitObservations = 6;  // as `ball fit`

py::dict Fit(const py::array_t<double, py::array::c_style | py::array::forcecast>& times_s,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& positions_m, std::uint64_t seed,
             int threads, int population, int generations, int restarts, double radius_m, double mass_kg,
             double table_z_m, double time_limit_s) {
  if (times_s.ndim() != 1) throw py::value_error("times_s must have shape (n,)");
  if (positions_m.ndim() != 2 || positions_m.shape(1) != 3 || positions_m.shape(0) != times_s.shape(0)) {
    throw py::value_error(
        "positions_m must have shape (n, 3) for n = len(times_s) = " + std::to_string(times_s.shape(0)) + ", got " +
        std::string(py::str(positions_m.attr("shape"))));
  }
  BallObservations3d obs;
  const py::ssize_t n = times_s.shape(0);
  obs.times_s.assign(times_s.data(), times_s.data() + n);
  obs.positions_m.resize(n);
  std::memcpy(obs.positions_m.data()->data(), positions_m.data(), sizeof(double) * 3 * n);
  if (n < kMinFitObservations) {
    throw py::value_error("too few observations for a fit: " + std::to_string(n) + ", need at least " +
                          std::to_string(kMinFitObservations));
  }
  BallFitOptions fo;
  fo.world.radius_m = radius_m;
  fo.world.table_z_m = table_z_m;
  fo.mass_kg = mass_kg;
  fo.threads = threads;
  fo.de.seed = seed;
  fo.de.population = population;
  fo.de.generations = generations;
  fo.restarts = restarts;
  fo.time_limit_s = time_limit_s;
  if (auto msg = fo.Validate(); !msg.empty()) throw py::value_error("ball fit options: " + msg);
  BallFitResult fit;
  {
    py::gil_scoped_release release;
    fit = FitBall3d(obs, fo);
  }
  BallThrowFile file{fo.world, fit.params, {}, nlohmann::json::object()};
  file.extra["fit"] = BallFitStatisticsJson(fit);
  file.extra["fit"]["seed"] = seed;
  return FromJson(BallThrowToJson(file));
}

py::tuple ReadObservations(const std::string& path, const std::string& format) {
  BallFileFormat f = ParseBallFileFormat(format);
  if (f == BallFileFormat::kAuto) f = DetectBallFileFormat(path);
  const BallObservations3d obs = ReadBallObservations3d(path, f);
  const auto n = static_cast<py::ssize_t>(obs.times_s.size());
  py::array_t<double> t(n), p({n, py::ssize_t{3}});
  std::memcpy(t.mutable_data(), obs.times_s.data(), sizeof(double) * n);
  std::memcpy(p.mutable_data(), obs.positions_m.data()->data(), sizeof(double) * 3 * n);
  return py::make_tuple(t, p);
}

}  // namespace

void BindBall(py::module_& ball) {
  ball.def("fit", &Fit, "times_s"_a, "positions_m"_a, py::kw_only(), "seed"_a = 1, "threads"_a = 0, "population"_a = 36,
           "generations"_a = 600, "restarts"_a = 2, "radius_m"_a = 0.02, "mass_kg"_a = 0.0027, "table_z_m"_a = 0.0,
           "time_limit_s"_a = 10.0,
           "Fits a throw (scene properties and initial state, docs/ball.md) to 3D ball centres: "
           "times_s float[n] strictly increasing, positions_m float[n, 3] in the table frame (m). "
           "The defaults are `mbtrack ball fit`'s for a t,x,y,z CSV (unbounded table at z = "
           "table_z_m, no priors). Returns a dict like FIT.json without the sampled trajectory "
           "(position_m, velocity_m_s, angular_velocity_rad_s, restitution, ..., world, fit). "
           "Releases the GIL; raises ValueError for bad observations or options.");
  ball.def("read_observations", &ReadObservations, "path"_a, "format"_a = "auto",
           "Reads a 3D observation file ('auto', 'csv', 'tt3d' or 'spindoe'): returns (times_s "
           "float64[n], positions_m float64[n, 3]).");
}

}  // namespace mbtrack::python
