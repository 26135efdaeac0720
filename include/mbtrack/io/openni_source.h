// Live depth cameras and their recordings through OpenNI2 (Kinect v1, Asus Xtion, PrimeSense
// Carmine, Orbbec Astra; Debian's libopenni2-dev): `openni:` (the first device), `openni:URI`
// (a given device, e.g. a URI that OpenNI2 lists, or its DummyDevice "Dummy") and `FILE.oni`.
//
// What the source does with a device (docs/cameras.md):
// - opens depth in millimetres (PIXEL_FORMAT_DEPTH_1_MM or DEPTH_100_UM) and, when the device
//   has one, colour (RGB888) of the same size; turns mirroring off, depth-to-colour
//   registration and depth-colour frame sync on where the device supports them;
// - derives pinhole intrinsics from the field of view the device reports
// (IntrinsicsFromFieldOfView;
//   registered: the colour camera's, since depth is then reprojected into it), or, when it
//   reports none, from the Kinect v1 depth camera's (core/camera.h's defaults, scaled);
// - plays a recording once, every frame (manual playback speed), and reports its end.
// Frames are numbered 0, 1, 2, ... in the order they are delivered (a live camera drops frames
// while the caller is busy; dropped_frames() counts them).
//
// Built without OpenNI2 (MBTRACK_OPENNI2 off or the library missing), Open() throws
// "mbtrack was built without OpenNI2 (install libopenni2-dev and rebuild)"; the pure functions
// below are always there.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mbtrack/core/camera.h"
#include "mbtrack/core/image.h"
#include "mbtrack/io/frame_source.h"
#include "mbtrack/observe/skin_model.h"  // Rgb8

namespace mbtrack {

/// Pinhole intrinsics of a width x height image whose horizontal and vertical fields of view
/// are hfov_rad and vfov_rad: fx = width / (2 tan(hfov / 2)), fy = height / (2 tan(vfov / 2)),
/// cx = (width - 1) / 2, cy = (height - 1) / 2 (pixel centres at integer coordinates,
/// core/camera.h). Throws std::invalid_argument for a size < 1 or a field of view outside
/// (0, pi).
Intrinsics IntrinsicsFromFieldOfView(int width, int height, double hfov_rad, double vfov_rad);

/// The horizontal and vertical fields of view (radians) of the Kinect v1 depth camera as
/// core/camera.h's default Intrinsics give them: the fallback for a device that reports none.
std::pair<double, double> NominalFieldOfView();

/// OpenNI depth pixels (16-bit, `stride_bytes` per row) to millimetres: value * mm_per_unit
/// (1 for DEPTH_1_MM, 0.1 for DEPTH_100_UM), 0 stays 0 (no measurement); `mirrored` flips each
/// row back. `out` is resized to width x height.
void DepthPixelsToMillimetres(const std::uint16_t* pixels, int width, int height, int stride_bytes, double mm_per_unit,
                              bool mirrored, Image<float>* out);

/// OpenNI RGB888 pixels (`stride_bytes` per row) to an Image<Rgb8>; `mirrored` flips each row.
void Rgb888PixelsToImage(const std::uint8_t* pixels, int width, int height, int stride_bytes, bool mirrored,
                         Image<Rgb8>* out);

/// True when mbtrack was built with OpenNI2.
bool OpenNiAvailable();

struct OpenNiOptions {
  /// Live devices: Ctrl-C (SIGINT) ends the stream: Next() returns false. The handler is
  /// installed for the source's lifetime (the previous one restored after) and fires once, so
  /// a second Ctrl-C kills as usual.
  bool end_on_interrupt = false;
  /// No depth frame for this long: an error (a camera unplugged, a recording that plays no
  /// frames).
  double timeout_s = 5.0;
  /// Open the colour stream when the device has one.
  bool color = true;
};

/// A camera or recording opened through OpenNI2. Not thread-safe; several may be open at once
/// (OpenNI2 is initialized once per process and shut down with the last source).
class OpenNiSource : public FrameSource {
 public:
  /// Opens "openni:", "openni:URI" or FILE.oni. Throws std::runtime_error with one line naming
  /// the input and OpenNI2's own message, e.g. "openni: no device found (is the camera plugged
  /// in?)", "rec.oni: no such file", "rec.oni: cannot open: ..."; std::invalid_argument for
  /// bad options.
  static std::unique_ptr<OpenNiSource> Open(const std::string& input, const OpenNiOptions& options = {});
  ~OpenNiSource() override;

  const Camera& camera() const override;
  /// Depth frames of a recording; -1 for a live device.
  int num_frames() const override;
  bool Next(SequenceFrame* frame) override;

  /// The device's name and vendor as OpenNI2 reports them ("oni File" for a recording).
  std::string device_name() const;
  bool is_recording() const;
  bool has_color() const;
  /// Depth registered to colour by the device (live devices only; a recording cannot say).
  bool registered() const;
  /// "device" (the reported field of view) or "nominal" (NominalFieldOfView()).
  std::string intrinsics_origin() const;
  /// Frames a live device delivered while the caller was busy (gaps in its frame numbers).
  int dropped_frames() const;
  /// What the source could not do as wished, one line each (no registration, no frame sync,
  /// a nominal field of view, colour left out), for the caller to report.
  const std::vector<std::string>& notes() const;

  struct Impl;

 private:
  explicit OpenNiSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mbtrack
