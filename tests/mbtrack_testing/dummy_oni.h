// Test recordings without a camera: OpenNI2's DummyDevice (URI "Dummy": 320x240 depth in mm,
// RGB888 colour, 30 frames/s) recorded into an .oni file by OpenNI2's own Recorder.
//
// Such a file does not play as it is: OpenNI2 2.2's file driver drops every frame of a stream
// whose recording holds no cropping record (PlayerStream::OnNewDataCallback), and the Recorder
// writes one only for streams that support cropping, which the DummyDevice's do not; nor does
// it report a field of view. With `playable`, RecordDummyOni rewrites, for each stream, two
// records that the player does not use (the OpenNI 1 supported-modes count and list) into an
// "xnCropping" record (cropping off) and an "xnFOV" record of exactly their total size, so that
// no offset in the file (seek tables, undo positions) changes. Needs MBTRACK_HAVE_OPENNI2.
#pragma once

#include <OpenNI.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

namespace mbtrack::testing {

struct DummyOniOptions {
  int frames = 10;        // depth frames read while recording (a few less may be recorded)
  bool color = true;      // record the colour stream too (uncompressed)
  bool playable = true;   // add the cropping and field-of-view records (see above)
  double hfov_rad = 1.0;  // the field of view written when playable
  double vfov_rad = 0.8;
};

namespace dummy_oni_internal {

constexpr std::uint32_t kRecordMagic = 0x0052494e;  // "NIR\0"
constexpr size_t kFileHeaderSize = 24;
constexpr size_t kRecordHeaderSize = 28;  // magic, type, node, fields size, payload size, undo pos
constexpr std::uint32_t kIntProperty = 3;
constexpr std::uint32_t kGeneralProperty = 6;
constexpr std::uint32_t kEnd = 14;

inline std::uint32_t U32(const std::vector<char>& b, size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
// A general-property record of exactly `total` bytes (the name padded with NULs to fit).
inline std::vector<char> GeneralRecord(std::uint32_t node, const std::string& name, const void* data,
                                       std::uint32_t size, size_t total) {
  const auto name_len = static_cast<std::uint32_t>(total - kRecordHeaderSize - 4 - 4 - size);
  std::vector<char> r(total, '\0');
  const std::uint32_t header[5] = {kRecordMagic, kGeneralProperty, node, static_cast<std::uint32_t>(total), 0};
  std::memcpy(r.data(), header, sizeof header);  // the undo position (8 bytes) stays 0
  std::memcpy(r.data() + kRecordHeaderSize, &name_len, 4);
  std::memcpy(r.data() + kRecordHeaderSize + 4, name.data(), name.size());
  std::memcpy(r.data() + kRecordHeaderSize + 4 + name_len, &size, 4);
  std::memcpy(r.data() + kRecordHeaderSize + 8 + name_len, data, size);
  return r;
}

// Returns an error message, or empty when every stream got its records.
inline std::string MakePlayable(const std::string& path, int streams, double hfov, double vfov) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int patched = 0;
  size_t pos = kFileHeaderSize;
  while (pos + kRecordHeaderSize <= b.size() && U32(b, pos) == kRecordMagic) {
    const std::uint32_t type = U32(b, pos + 4), node = U32(b, pos + 8);
    size_t size = size_t{U32(b, pos + 12)} + U32(b, pos + 16);
    if (type == kEnd) break;
    if (type == kIntProperty) {
      const std::string name(b.data() + pos + kRecordHeaderSize + 4);
      const size_t next = pos + size;
      if (name == "xnSupportedMapOutputModesCount" && next + kRecordHeaderSize <= b.size() &&
          U32(b, next + 4) == kGeneralProperty &&
          std::string(b.data() + next + kRecordHeaderSize + 4) == "xnSupportedMapOutputModes") {
        const size_t both = size + U32(b, next + 12) + U32(b, next + 16);
        const char cropping[12] = {};  // XnCropping: off
        const double fov[2] = {hfov, vfov};
        constexpr size_t kCroppingRecord = kRecordHeaderSize + 4 + 11 + 4 + sizeof cropping;
        const std::vector<char> c = GeneralRecord(node, "xnCropping", cropping, sizeof cropping, kCroppingRecord);
        const std::vector<char> f = GeneralRecord(node, "xnFOV", fov, sizeof fov, both - kCroppingRecord);
        std::memcpy(b.data() + pos, c.data(), c.size());
        std::memcpy(b.data() + pos + c.size(), f.data(), f.size());
        size = both;  // past both new records
        ++patched;
      }
    }
    pos += size;
  }
  if (patched != streams)
    return path + ": patched " + std::to_string(patched) + " of " + std::to_string(streams) + " streams";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(b.data(), static_cast<std::streamsize>(b.size()));
  return out ? std::string() : path + ": cannot rewrite";
}

}  // namespace dummy_oni_internal

/// Records the DummyDevice into `path`; returns an error message, or empty on success.
inline std::string RecordDummyOni(const std::string& path, const DummyOniOptions& o) {
  using namespace openni;
  if (OpenNI::initialize() != STATUS_OK) return std::string("OpenNI2: ") + OpenNI::getExtendedError();
  std::string error;
  {
    Device device;
    VideoStream depth, color;
    Recorder recorder;
    if (device.open("Dummy") != STATUS_OK || depth.create(device, SENSOR_DEPTH) != STATUS_OK ||
        (o.color && color.create(device, SENSOR_COLOR) != STATUS_OK) || recorder.create(path.c_str()) != STATUS_OK ||
        recorder.attach(depth) != STATUS_OK || (o.color && recorder.attach(color, false) != STATUS_OK) ||
        depth.start() != STATUS_OK || (o.color && color.start() != STATUS_OK) || recorder.start() != STATUS_OK) {
      error = std::string("DummyDevice: ") + OpenNI::getExtendedError();
    } else {
      for (int i = 0; i < o.frames; ++i) {
        VideoFrameRef f;
        depth.readFrame(&f);
      }
    }
    // Streams first: the Recorder starts and stops asynchronously, and destroying it while a
    // frame arrives deadlocks OpenNI2 (the frame callback and the detach take two locks in
    // opposite orders). The DummyDevice's frame threads end after their next frame (33 ms);
    // destroyed before, a stream crashes the process (see io/openni_source.cc).
    depth.stop();
    color.stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    recorder.stop();
    recorder.destroy();  // writes the seek tables and the end record
    depth.destroy();
    color.destroy();
    device.close();
  }
  OpenNI::shutdown();
  if (error.empty() && o.playable) {
    error = dummy_oni_internal::MakePlayable(path, o.color ? 2 : 1, o.hfov_rad, o.vfov_rad);
  }
  return error;
}

}  // namespace mbtrack::testing
