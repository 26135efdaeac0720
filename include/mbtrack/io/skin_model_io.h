// Skin models as JSON files (the observe layer holds no file formats):
//   {"format": "mbtrack_skin_model", "version": 1, "bins": 64, "skin_prior": 0.2,
//    "chrominance": "bt601_cbcr_intensity_normalised",
//    "skin": [bins*bins numbers], "nonskin": [bins*bins numbers]}
// Histogram bin (cb, cr) is at index cb * bins + cr (observe/skin_model.h).
#pragma once

#include <string>

#include "mbtrack/observe/skin_model.h"

namespace mbtrack {

/// Writes `model`; throws std::runtime_error naming the file if it cannot be written.
void WriteSkinModel(const std::string& path, const SkinModel& model);

/// Reads a model; throws std::runtime_error naming the file for a missing or unreadable file,
/// invalid JSON, a wrong format tag or invalid histograms or prior.
SkinModel ReadSkinModel(const std::string& path);

/// The repository's default model file, data/skin/default_skin_model.json (the same model as
/// DefaultSkinModel()).
inline constexpr const char* kDefaultSkinModelFile = "data/skin/default_skin_model.json";

}  // namespace mbtrack
