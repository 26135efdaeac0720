// The sensor model of the synthetic sequences (synth/sequence_synthesizer.h, whose opening
// comment lists its effects in order; docs/data.md, "Synthetic sequences"): named presets of
// SynthOptions' sensor fields.
#pragma once

#include <string>

namespace mbtrack {

/// Named settings of the sensor model (docs/data.md, "Sensor presets"). kDefault: what the
/// project's recorded synthetic results use (1 px silhouette band, 0.2 % dropouts, shadows,
/// 1/8 px disparity steps, no noise); kKinect1: a Kinect v1 as in ../shared/realdata/hand/*-kinect
/// (sigma 1.5 mm noise, depth dropped with p = 0.6 within 2 px of silhouettes, at grazing angles
/// and in small holes, 0.5 % dropouts, shadows, 1/8 px disparity steps); kClean: the paper's
/// clean setting (no sensor effect at all).
enum class SensorPreset { kDefault, kKinect1, kClean };
/// "default", "kinect1", "clean" and back (throws std::invalid_argument naming the choices).
const char* SensorPresetName(SensorPreset preset);
SensorPreset ParseSensorPreset(const std::string& name);

}  // namespace mbtrack
