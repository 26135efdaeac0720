#include "mbtrack/io/openni_source.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#ifdef MBTRACK_HAVE_OPENNI2
#include <OpenNI.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <tuple>
#endif

namespace mbtrack {

Intrinsics IntrinsicsFromFieldOfView(int width, int height, double hfov_rad, double vfov_rad) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be at least 1x1");
  }
  const auto valid = [](double fov) { return fov > 0 && fov < std::numbers::pi; };
  if (!valid(hfov_rad) || !valid(vfov_rad)) {
    throw std::invalid_argument("field of view " + std::to_string(hfov_rad) + " x " + std::to_string(vfov_rad) +
                                " rad must be in (0, pi)");
  }
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = width / (2 * std::tan(hfov_rad / 2));
  k.fy = height / (2 * std::tan(vfov_rad / 2));
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

std::pair<double, double> NominalFieldOfView() {
  const Intrinsics k;  // the Kinect v1 depth camera
  return {2 * std::atan(k.width / (2 * k.fx)), 2 * std::atan(k.height / (2 * k.fy))};
}

void DepthPixelsToMillimetres(const std::uint16_t* pixels, int width, int height, int stride_bytes, double mm_per_unit,
                              bool mirrored, Image<float>* out) {
  if (width < 1 || height < 1 || stride_bytes < 2 * width) {
    throw std::invalid_argument("depth frame " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                                std::to_string(stride_bytes) + " bytes per row");
  }
  if (out->width() != width || out->height() != height) *out = Image<float>(width, height);
  const auto scale = static_cast<float>(mm_per_unit);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(pixels);
  for (int y = 0; y < height; ++y) {
    const auto* src = reinterpret_cast<const std::uint16_t*>(bytes + static_cast<size_t>(y) * stride_bytes);
    float* dst = out->row(y);
    if (mirrored) {
      for (int x = 0; x < width; ++x) dst[x] = static_cast<float>(src[width - 1 - x]) * scale;
    } else {
      for (int x = 0; x < width; ++x) dst[x] = static_cast<float>(src[x]) * scale;
    }
  }
}

void Rgb888PixelsToImage(const std::uint8_t* pixels, int width, int height, int stride_bytes, bool mirrored,
                         Image<Rgb8>* out) {
  if (width < 1 || height < 1 || stride_bytes < 3 * width) {
    throw std::invalid_argument("colour frame " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                                std::to_string(stride_bytes) + " bytes per row");
  }
  if (out->width() != width || out->height() != height) *out = Image<Rgb8>(width, height);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = pixels + static_cast<size_t>(y) * stride_bytes;
    Rgb8* dst = out->row(y);
    for (int x = 0; x < width; ++x) {
      const std::uint8_t* p = src + 3 * (mirrored ? width - 1 - x : x);
      dst[x] = {p[0], p[1], p[2]};
    }
  }
}

#ifndef MBTRACK_HAVE_OPENNI2

bool OpenNiAvailable() { return false; }

// Never constructed: Open() throws.
struct OpenNiSource::Impl {
  Camera camera;
  std::vector<std::string> notes;
};

std::unique_ptr<OpenNiSource> OpenNiSource::Open(const std::string& input, const OpenNiOptions&) {
  throw std::runtime_error((input == "openni:" ? std::string("openni") : input) +
                           ": mbtrack was built without OpenNI2 (install libopenni2-dev and rebuild)");
}
OpenNiSource::OpenNiSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenNiSource::~OpenNiSource() = default;
const Camera& OpenNiSource::camera() const { return impl_->camera; }
int OpenNiSource::num_frames() const { return 0; }
bool OpenNiSource::Next(SequenceFrame*) { return false; }
std::string OpenNiSource::device_name() const { return {}; }
bool OpenNiSource::is_recording() const { return false; }
bool OpenNiSource::has_color() const { return false; }
bool OpenNiSource::registered() const { return false; }
std::string OpenNiSource::intrinsics_origin() const { return {}; }
int OpenNiSource::dropped_frames() const { return 0; }
const std::vector<std::string>& OpenNiSource::notes() const { return impl_->notes; }

#else  // MBTRACK_HAVE_OPENNI2

bool OpenNiAvailable() { return true; }

namespace {

using Clock = std::chrono::steady_clock;

// How the input is named in messages: "openni" for the first device, else as given.
std::string InputName(const std::string& input) { return input == "openni:" ? "openni" : input; }

// OpenNI2's extended error on one line (it indents with tabs and ends lines with newlines).
std::string OpenNiError() {
  std::string out;
  for (const char* p = openni::OpenNI::getExtendedError(); p && *p; ++p) {
    const bool space = *p == '\t' || *p == '\n' || *p == '\r' || *p == ' ';
    if (space) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += *p;
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out.empty() ? "no reason given" : out;
}

bool IsDepthFormat(openni::PixelFormat f) {
  return f == openni::PIXEL_FORMAT_DEPTH_1_MM || f == openni::PIXEL_FORMAT_DEPTH_100_UM;
}

// Ctrl-C while a live stream is open: a flag that Next() polls. SA_RESETHAND makes the handler
// fire once, so a second Ctrl-C kills the process as usual. Scopes nest (several sources): the
// outermost restores the handler found before it.
volatile std::sig_atomic_t g_interrupted = 0;
int g_interrupt_scopes = 0;
struct sigaction g_previous_sigint;

extern "C" void OnInterrupt(int) { g_interrupted = 1; }

class InterruptScope {
 public:
  InterruptScope() {
    if (g_interrupt_scopes++ > 0) return;
    g_interrupted = 0;
    struct sigaction action = {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &g_previous_sigint);
  }
  ~InterruptScope() {
    if (--g_interrupt_scopes > 0) return;
    sigaction(SIGINT, &g_previous_sigint, nullptr);
  }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  bool interrupted() const { return g_interrupted != 0; }
};

// A supported mode of `sensor` in `format` of width x height (any size when width is 0),
// preferring 30 frames per second; false when there is none.
bool FindMode(const openni::SensorInfo* sensor, openni::PixelFormat format, int width, int height,
              openni::VideoMode* mode) {
  if (!sensor) return false;
  const openni::Array<openni::VideoMode>& modes = sensor->getSupportedVideoModes();
  int best = -1;
  for (int i = 0; i < modes.getSize(); ++i) {
    const openni::VideoMode& m = modes[i];
    if (m.getPixelFormat() != format) continue;
    if (width > 0 && (m.getResolutionX() != width || m.getResolutionY() != height)) continue;
    if (best < 0 || (m.getFps() == 30 && modes[best].getFps() != 30)) best = i;
  }
  if (best < 0) return false;
  *mode = modes[best];
  return true;
}

// The stream's field of view when it reports a plausible one.
bool FieldOfView(const openni::VideoStream& stream, double* hfov, double* vfov) {
  *hfov = stream.getHorizontalFieldOfView();
  *vfov = stream.getVerticalFieldOfView();
  const auto valid = [](double f) { return std::isfinite(f) && f > 0.01 && f < 3.1; };
  return valid(*hfov) && valid(*vfov);
}

// Frames of a depth stream without a colour frame yet, skipped at the start (a recording often
// begins with depth), before the colour stream is given up for depth only.
constexpr int kMaxDepthWithoutColor = 30;

}  // namespace

struct OpenNiSource::Impl {
  std::string name;  // the input as messages name it
  OpenNiOptions options;
  bool initialized = false;
  openni::Device device;
  openni::VideoStream depth;
  openni::VideoStream color;
  bool depth_started = false;
  bool color_started = false;
  bool is_file = false;
  bool registered = false;
  bool depth_mirrored = false;
  bool color_mirrored = false;
  int num_frames = -1;
  Camera camera;
  std::string intrinsics_origin = "device";
  std::vector<std::string> notes;
  std::unique_ptr<InterruptScope> interrupt;
  openni::VideoFrameRef latest_color;
  int emitted = 0;
  int last_device_index = -1;
  int dropped = 0;
  int depth_without_color = 0;

  ~Impl() {
    latest_color.release();
    if (depth_started) depth.stop();
    if (color_started) color.stop();
    // OpenNI2's DummyDevice driver ends its frame threads only after their next frame (33 ms):
    // destroyed before that, a stream (or the unloaded driver) crashes the process.
    if ((depth_started || color_started) && !is_file) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    depth.destroy();
    color.destroy();
    device.close();
    if (initialized) openni::OpenNI::shutdown();
  }

  [[noreturn]] void Fail(const std::string& what) const { throw std::runtime_error(name + ": " + what); }
  void DropColor(const std::string& why) {
    if (color_started) color.stop();
    color_started = false;
    color.destroy();
    latest_color.release();
    notes.push_back("colour left out: " + why);
  }

  void OpenDevice(const std::string& input) {
    if (input.starts_with("openni:")) {
      const std::string uri = input.substr(7);
      if (uri.empty()) {
        openni::Array<openni::DeviceInfo> devices;
        openni::OpenNI::enumerateDevices(&devices);
        if (devices.getSize() == 0) Fail("no device found (is the camera plugged in?)");
        if (device.open(openni::ANY_DEVICE) != openni::STATUS_OK)
          Fail("cannot open the first device: " + OpenNiError());
      } else if (device.open(uri.c_str()) != openni::STATUS_OK) {
        Fail("cannot open: " + OpenNiError() + " (openni: alone opens the first camera)");
      }
    } else {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(input, ec)) Fail("no such file");
      if (device.open(input.c_str()) != openni::STATUS_OK) Fail("cannot open: " + OpenNiError());
    }
    is_file = device.isFile();
  }

  void OpenDepth() {
    if (!device.hasSensor(openni::SENSOR_DEPTH)) Fail("has no depth sensor");
    if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK) {
      Fail("cannot open the depth stream: " + OpenNiError());
    }
    openni::VideoMode mode = depth.getVideoMode();
    if (!IsDepthFormat(mode.getPixelFormat()) && !is_file) {
      openni::VideoMode mm;
      const openni::SensorInfo* info = device.getSensorInfo(openni::SENSOR_DEPTH);
      if ((FindMode(info, openni::PIXEL_FORMAT_DEPTH_1_MM, mode.getResolutionX(), mode.getResolutionY(), &mm) ||
           FindMode(info, openni::PIXEL_FORMAT_DEPTH_1_MM, 0, 0, &mm)) &&
          depth.setVideoMode(mm) == openni::STATUS_OK) {
        mode = depth.getVideoMode();
      }
    }
    if (!IsDepthFormat(mode.getPixelFormat())) {
      Fail("depth pixel format " + std::to_string(static_cast<int>(mode.getPixelFormat())) +
           " is not supported (DEPTH_1_MM or DEPTH_100_UM)");
    }
    if (!is_file && depth.isPropertySupported(openni::STREAM_PROPERTY_MIRRORING)) depth.setMirroringEnabled(false);
    depth_mirrored = depth.getMirroringEnabled();  // a recording keeps its own: flipped back
  }

  // Colour of depth's size in RGB888, or none (with a note). Returns whether it is open.
  bool OpenColor() {
    if (!options.color || !device.hasSensor(openni::SENSOR_COLOR)) return false;
    if (color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK) {
      notes.push_back("colour left out: cannot open the colour stream: " + OpenNiError());
      return false;
    }
    const openni::VideoMode d = depth.getVideoMode();
    openni::VideoMode mode = color.getVideoMode();
    const auto fits = [&](const openni::VideoMode& m) {
      return m.getPixelFormat() == openni::PIXEL_FORMAT_RGB888 && m.getResolutionX() == d.getResolutionX() &&
             m.getResolutionY() == d.getResolutionY();
    };
    if (!fits(mode) && !is_file) {
      openni::VideoMode rgb;
      if (FindMode(device.getSensorInfo(openni::SENSOR_COLOR), openni::PIXEL_FORMAT_RGB888, d.getResolutionX(),
                   d.getResolutionY(), &rgb) &&
          color.setVideoMode(rgb) == openni::STATUS_OK) {
        mode = color.getVideoMode();
      }
    }
    if (!fits(mode)) {
      DropColor("no RGB888 colour of the depth's size " + std::to_string(d.getResolutionX()) + "x" +
                std::to_string(d.getResolutionY()));
      return false;
    }
    if (is_file && device.getPlaybackControl()->getNumberOfFrames(color) <= 0) {
      DropColor("the recording has no colour frames");
      return false;
    }
    if (!is_file && color.isPropertySupported(openni::STREAM_PROPERTY_MIRRORING)) color.setMirroringEnabled(false);
    color_mirrored = color.getMirroringEnabled();
    return true;
  }

  void Register() {
    if (is_file) return;  // a recording's registration is what it was recorded with
    if (device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) &&
        device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == openni::STATUS_OK) {
      registered = true;
    } else {
      notes.push_back(
          "depth is not registered to colour (the device cannot): colour pixels may be offset from "
          "depth");
    }
    if (device.setDepthColorSyncEnabled(true) != openni::STATUS_OK) {
      notes.push_back("no depth-colour frame sync: colour may be one frame older than depth");
    }
  }

  // Registered depth is reprojected into the colour camera, so its intrinsics are the colour's.
  void DeriveIntrinsics() {
    const openni::VideoMode d = depth.getVideoMode();
    double hfov = 0, vfov = 0;
    const bool known = (registered && FieldOfView(color, &hfov, &vfov)) || FieldOfView(depth, &hfov, &vfov);
    if (!known) {
      std::tie(hfov, vfov) = NominalFieldOfView();
      intrinsics_origin = "nominal";
      char note[160];
      std::snprintf(note, sizeof note,
                    "the device reports no field of view: the Kinect v1 depth camera's (%.1f x %.1f degrees) "
                    "is used",
                    hfov * 180 / std::numbers::pi, vfov * 180 / std::numbers::pi);
      notes.push_back(note);
    }
    camera.intrinsics = IntrinsicsFromFieldOfView(d.getResolutionX(), d.getResolutionY(), hfov, vfov);
  }

  void Start() {
    if (is_file) {
      // Every frame once: manual speed plays one frame per request instead of dropping frames
      // while the caller is busy, and no repeat makes the end of the file the end.
      openni::PlaybackControl* playback = device.getPlaybackControl();
      playback->setRepeatEnabled(false);
      playback->setSpeed(-1);
      num_frames = playback->getNumberOfFrames(depth);
    }
    if (depth.start() != openni::STATUS_OK) Fail("cannot start the depth stream: " + OpenNiError());
    depth_started = true;
    if (color.isValid()) {
      if (color.start() == openni::STATUS_OK) {
        color_started = true;
      } else {
        DropColor("cannot start the colour stream: " + OpenNiError());
      }
    }
  }

  bool AtEnd() const { return is_file && num_frames >= 0 && last_device_index >= num_frames; }

  bool Next(SequenceFrame* frame) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(options.timeout_s);
    while (true) {
      if (AtEnd() || (interrupt && interrupt->interrupted())) return false;
      // Colour first: with frame sync a depth frame and its colour frame arrive together, and
      // the colour must be taken before the depth that it goes with.
      openni::VideoStream* streams[2];
      int n = 0;
      if (color_started) streams[n++] = &color;
      streams[n++] = &depth;
      int ready = -1;
      const openni::Status s = openni::OpenNI::waitForAnyStream(streams, n, &ready, 100);
      if (s == openni::STATUS_TIME_OUT) {
        if (Clock::now() < deadline) continue;
        char what[200];
        std::snprintf(what, sizeof what, "no depth frame for %.1f s after frame %d", options.timeout_s, emitted);
        std::string hint = is_file ? " of " + std::to_string(num_frames) : " (was the camera unplugged?)";
        if (is_file && emitted == 0) {
          hint +=
              " (OpenNI2 plays no frames of a recording without cropping information, e.g. one of "
              "its DummyDevice)";
        }
        Fail(what + hint);
      }
      if (s != openni::STATUS_OK) Fail("waiting for frames: " + OpenNiError());
      openni::VideoFrameRef f;
      if (streams[ready]->readFrame(&f) != openni::STATUS_OK) Fail("cannot read a frame: " + OpenNiError());
      if (streams[ready] == &color) {
        latest_color = f;
        continue;
      }
      const int index = f.getFrameIndex();
      if (!is_file && last_device_index >= 0 && index > last_device_index + 1) {
        dropped += index - last_device_index - 1;
      }
      last_device_index = index;
      if (color_started && !latest_color.isValid()) {
        if (++depth_without_color <= kMaxDepthWithoutColor) continue;
        DropColor("no colour frame came with the first " + std::to_string(kMaxDepthWithoutColor) + " depth frames");
      }
      Convert(f, frame);
      frame->index = emitted++;
      return true;
    }
  }

  void Convert(const openni::VideoFrameRef& d, SequenceFrame* frame) const {
    const Intrinsics& k = camera.intrinsics;
    if (d.getWidth() != k.width || d.getHeight() != k.height || !IsDepthFormat(d.getVideoMode().getPixelFormat())) {
      Fail("depth frame " + std::to_string(d.getFrameIndex()) + " is " + std::to_string(d.getWidth()) + "x" +
           std::to_string(d.getHeight()) + " (format " +
           std::to_string(static_cast<int>(d.getVideoMode().getPixelFormat())) + "), the stream " +
           std::to_string(k.width) + "x" + std::to_string(k.height) + " in millimetres");
    }
    const double scale = d.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM ? 0.1 : 1.0;
    DepthPixelsToMillimetres(static_cast<const std::uint16_t*>(d.getData()), d.getWidth(), d.getHeight(),
                             d.getStrideInBytes(), scale, depth_mirrored, &frame->depth_mm);
    if (!color_started) {
      frame->rgb = Image<Rgb8>();
      return;
    }
    const openni::VideoFrameRef& c = latest_color;
    if (c.getWidth() != k.width || c.getHeight() != k.height ||
        c.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_RGB888) {
      Fail("colour frame " + std::to_string(c.getFrameIndex()) + " is " + std::to_string(c.getWidth()) + "x" +
           std::to_string(c.getHeight()) + ", not RGB888 of the depth's size");
    }
    Rgb888PixelsToImage(static_cast<const std::uint8_t*>(c.getData()), c.getWidth(), c.getHeight(),
                        c.getStrideInBytes(), color_mirrored, &frame->rgb);
  }
};

std::unique_ptr<OpenNiSource> OpenNiSource::Open(const std::string& input, const OpenNiOptions& options) {
  if (!(options.timeout_s > 0)) throw std::invalid_argument("OpenNI timeout must be positive");
  auto impl = std::make_unique<Impl>();
  impl->name = InputName(input);
  impl->options = options;
  if (openni::OpenNI::initialize() != openni::STATUS_OK) impl->Fail("OpenNI2 cannot start: " + OpenNiError());
  impl->initialized = true;
  impl->OpenDevice(input);
  impl->OpenDepth();
  if (impl->OpenColor()) impl->Register();
  impl->DeriveIntrinsics();
  impl->Start();
  if (options.end_on_interrupt && !impl->is_file) impl->interrupt = std::make_unique<InterruptScope>();
  return std::unique_ptr<OpenNiSource>(new OpenNiSource(std::move(impl)));
}

OpenNiSource::OpenNiSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OpenNiSource::~OpenNiSource() = default;
const Camera& OpenNiSource::camera() const { return impl_->camera; }
int OpenNiSource::num_frames() const { return impl_->num_frames; }
bool OpenNiSource::Next(SequenceFrame* frame) { return impl_->Next(frame); }
std::string OpenNiSource::device_name() const {
  const openni::DeviceInfo& info = impl_->device.getDeviceInfo();
  const std::string vendor = info.getVendor() ? info.getVendor() : "";
  const std::string name = info.getName() ? info.getName() : "";
  return vendor.empty() ? name : name.empty() ? vendor : vendor + " " + name;
}
bool OpenNiSource::is_recording() const { return impl_->is_file; }
bool OpenNiSource::has_color() const { return impl_->color_started; }
bool OpenNiSource::registered() const { return impl_->registered; }
std::string OpenNiSource::intrinsics_origin() const { return impl_->intrinsics_origin; }
int OpenNiSource::dropped_frames() const { return impl_->dropped; }
const std::vector<std::string>& OpenNiSource::notes() const { return impl_->notes; }

#endif  // MBTRACK_HAVE_OPENNI2

}  // namespace mbtrack
