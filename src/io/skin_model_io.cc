#include "mbtrack/io/skin_model_io.h"

#include <cmath>
#include <stdexcept>

#include "mbtrack/io/file_output.h"
#include "mbtrack/io/json_io.h"

namespace mbtrack {
namespace {

constexpr const char* kFormat = "mbtrack_skin_model";
constexpr const char* kChrominance = "bt601_cbcr_intensity_normalised";

// Six significant digits: the file stays small and P(skin | bin) moves by < 1e-5.
double Rounded(double v) {
  if (v == 0) return 0;
  const double scale = std::pow(10.0, 5 - std::floor(std::log10(std::abs(v))));
  return std::round(v * scale) / scale;
}

std::vector<double> Numbers(const nlohmann::json& j, const char* key, const std::string& path) {
  if (!j.contains(key) || !j.at(key).is_array()) {
    throw std::runtime_error(path + ": missing list \"" + key + "\"");
  }
  std::vector<double> v;
  for (const auto& x : j.at(key)) {
    if (!x.is_number()) throw std::runtime_error(path + ": \"" + key + "\" must hold numbers only");
    v.push_back(x.get<double>());
  }
  return v;
}

}  // namespace

void WriteSkinModel(const std::string& path, const SkinModel& model) {
  const SkinHistograms& h = model.histograms();
  nlohmann::json skin = nlohmann::json::array(), nonskin = nlohmann::json::array();
  for (size_t i = 0; i < h.skin.size(); ++i) {
    skin.push_back(Rounded(h.skin[i]));
    nonskin.push_back(Rounded(h.nonskin[i]));
  }
  const nlohmann::json j = {{"format", kFormat},
                            {"version", 1},
                            {"chrominance", kChrominance},
                            {"bins", h.bins},
                            {"skin_prior", model.skin_prior()},
                            {"skin", std::move(skin)},
                            {"nonskin", std::move(nonskin)}};
  WriteTextFile(path, j.dump() + "\n");
}

SkinModel ReadSkinModel(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  // A string field, or "" when absent or not a string (nlohmann's value() throws a type_error
  // without the file's name for a field of another type).
  const auto text = [&j](const char* key) {
    return j.is_object() && j.contains(key) && j.at(key).is_string() ? j.at(key).get<std::string>() : std::string();
  };
  if (text("format") != kFormat) {
    throw std::runtime_error(path + ": not a skin model (\"format\" must be \"" + kFormat + "\")");
  }
  if (text("chrominance") != kChrominance) {
    throw std::runtime_error(path + ": unknown \"chrominance\" (expected \"" + kChrominance + "\")");
  }
  try {
    const double bins = RequireNumber(j, "bins", path);
    if (bins != std::floor(bins) || bins < 2 || bins > 256) {
      throw std::invalid_argument(path + ": \"bins\" must be an integer in [2, 256]");
    }
    SkinHistograms h;
    h.bins = static_cast<int>(bins);
    h.skin = Numbers(j, "skin", path);
    h.nonskin = Numbers(j, "nonskin", path);
    if (auto msg = h.Validate(); !msg.empty()) throw std::invalid_argument(path + ": " + msg);
    return SkinModel(std::move(h), RequireNumber(j, "skin_prior", path));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
}

}  // namespace mbtrack
