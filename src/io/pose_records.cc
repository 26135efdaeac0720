#include "mbtrack/io/pose_records.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace mbtrack {
namespace {

using nlohmann::json;

double FiniteNumber(const json& v, const std::string& what, const std::string& source) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw std::invalid_argument(source + ": " + what + " must be a finite number");
  }
  return v.get<double>();
}

Side ParseSide(const json& j, const std::string& source) {
  if (!j.contains("side")) return Side::kRight;
  const json& s = j.at("side");
  if (s == "right") return Side::kRight;
  if (s == "left") return Side::kLeft;
  throw std::invalid_argument(source + ": \"side\" must be \"right\" or \"left\"");
}

HandPoseRecord ParseHand(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a hand must be a JSON object");
  HandPoseRecord hand;
  hand.side = ParseSide(j, source);
  if (!j.contains("keypoints_mm")) throw std::invalid_argument(source + ": missing \"keypoints_mm\"");
  const json& k = j.at("keypoints_mm");
  if (!k.is_array() || k.size() != kHandKeypoints) {
    throw std::invalid_argument(source + ": \"keypoints_mm\" must be a list of " + std::to_string(kHandKeypoints) +
                                " [x, y, z] points");
  }
  for (int i = 0; i < kHandKeypoints; ++i) {
    const std::string what = "\"keypoints_mm\"[" + std::to_string(i) + "]";
    if (!k[i].is_array() || k[i].size() != 3) {
      throw std::invalid_argument(source + ": " + what + " must be [x, y, z]");
    }
    for (int c = 0; c < 3; ++c) hand.keypoints_mm[i][c] = FiniteNumber(k[i][c], what, source);
  }
  if (j.contains("params")) {
    const json& p = j.at("params");
    if (!p.is_array() || p.size() != kHandParams) {
      throw std::invalid_argument(source + ": \"params\" must have " + std::to_string(kHandParams) + " numbers");
    }
    for (size_t i = 0; i < p.size(); ++i) {
      hand.params.push_back(FiniteNumber(p[i], "\"params\"[" + std::to_string(i) + "]", source));
    }
  }
  if (j.contains("fit")) {
    const json& f = j.at("fit");
    if (!f.is_object() || !f.contains("explained") || !f.contains("confirmed")) {
      throw std::invalid_argument(source + ": \"fit\" must be {\"explained\": x, \"confirmed\": y}");
    }
    hand.fit_explained = FiniteNumber(f.at("explained"), "\"fit\".explained", source);
    hand.fit_confirmed = FiniteNumber(f.at("confirmed"), "\"fit\".confirmed", source);
    if (f.contains("unexplained_core")) {
      hand.fit_unexplained_core = FiniteNumber(f.at("unexplained_core"), "\"fit\".unexplained_core", source);
    }
  }
  return hand;
}

ObjectPoseRecord ParseObject(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": an object must be a JSON object");
  ObjectPoseRecord o;
  if (!j.contains("type") || !j.at("type").is_string()) {
    throw std::invalid_argument(source + ": an object needs a \"type\" string");
  }
  o.type = j.at("type").get<std::string>();
  if (j.contains("name")) {
    if (!j.at("name").is_string()) throw std::invalid_argument(source + ": \"name\" must be a string");
    o.name = j.at("name").get<std::string>();
  }
  if (!j.contains("world_from_object")) throw std::invalid_argument(source + ": missing \"world_from_object\"");
  const json& m = j.at("world_from_object");
  if (!m.is_array() || m.size() != 4) {
    throw std::invalid_argument(source + ": \"world_from_object\" must be a 4 x 4 matrix");
  }
  Eigen::Matrix4d t;
  for (int r = 0; r < 4; ++r) {
    if (!m[r].is_array() || m[r].size() != 4) {
      throw std::invalid_argument(source + ": \"world_from_object\" must be a 4 x 4 matrix");
    }
    for (int c = 0; c < 4; ++c) t(r, c) = FiniteNumber(m[r][c], "\"world_from_object\"", source);
  }
  const Eigen::Matrix3d rot = t.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 || rot.determinant() < 0 ||
      (t.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw std::invalid_argument(source + ": \"world_from_object\" is not a rigid transform (rotation and translation)");
  }
  o.world_from_object.matrix() = t;
  if (!j.contains("size_mm") || !j.at("size_mm").is_array() || j.at("size_mm").empty()) {
    throw std::invalid_argument(source + ": an object needs \"size_mm\", a list of sizes");
  }
  for (const json& v : j.at("size_mm")) {
    const double s = FiniteNumber(v, "\"size_mm\"", source);
    if (s <= 0) throw std::invalid_argument(source + ": \"size_mm\" values must be positive");
    o.size_mm.push_back(s);
  }
  return o;
}

json ObjectToJson(const ObjectPoseRecord& o) {
  json j = json::object();
  j["type"] = o.type;
  if (!o.name.empty()) j["name"] = o.name;
  json m = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(o.world_from_object.matrix()(r, c));
    m.push_back(std::move(row));
  }
  j["world_from_object"] = std::move(m);
  j["size_mm"] = o.size_mm;
  return j;
}

std::string ParseStatus(const json& j, const std::string& source) {
  if (!j.contains("status")) return {};
  if (!j.at("status").is_string()) throw std::invalid_argument(source + ": \"status\" must be a string");
  return j.at("status").get<std::string>();
}

json HandToJson(const HandPoseRecord& hand) {
  json j = json::object();
  json k = json::array();
  for (const Eigen::Vector3d& p : hand.keypoints_mm) k.push_back({p.x(), p.y(), p.z()});
  j["keypoints_mm"] = std::move(k);
  if (!hand.params.empty()) j["params"] = hand.params;
  if (hand.fit_explained && hand.fit_confirmed) {
    j["fit"] = {{"explained", *hand.fit_explained}, {"confirmed", *hand.fit_confirmed}};
    if (hand.fit_unexplained_core) j["fit"]["unexplained_core"] = *hand.fit_unexplained_core;
  }
  return j;
}

}  // namespace

bool IsPoseStatus(const std::string& status) {
  return status.empty() || status == "ok" || status == "tracking" || status == "tracked" || status == "reinitialized" ||
         status == "initialized";
}

bool HandPoseRecord::has_pose() const { return IsPoseStatus(status); }

PoseRecord ParsePoseRecord(const json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a record must be a JSON object");
  PoseRecord r;
  if (!j.contains("frame")) throw std::invalid_argument(source + ": missing \"frame\"");
  const double frame = FiniteNumber(j.at("frame"), "\"frame\"", source);
  if (frame != std::floor(frame) || frame < 0 || frame > 1e9) {
    throw std::invalid_argument(source + ": \"frame\" must be a non-negative integer");
  }
  r.frame = static_cast<int>(frame);
  if (j.contains("objective")) r.objective = FiniteNumber(j.at("objective"), "\"objective\"", source);
  if (j.contains("ms")) r.ms = FiniteNumber(j.at("ms"), "\"ms\"", source);
  r.status = ParseStatus(j, source);
  if (j.contains("hands")) {
    const json& hands = j.at("hands");
    if (!hands.is_array() || hands.size() > 2) {
      throw std::invalid_argument(source + ": \"hands\" must be a list of one or two hands");
    }
    for (size_t i = 0; i < hands.size(); ++i) {
      const std::string src = source + " hands[" + std::to_string(i) + "]";
      if (!hands[i].is_object() || !hands[i].contains("side")) {
        throw std::invalid_argument(src + ": each hand needs a \"side\"");
      }
      r.hands.push_back(ParseHand(hands[i], src));
      r.hands.back().status = ParseStatus(hands[i], src);
    }
    if (r.hands.size() == 2 && r.hands[0].side == r.hands[1].side) {
      throw std::invalid_argument(source + ": the two hands must be one left and one right");
    }
  } else if (j.contains("keypoints_mm")) {
    r.hands.push_back(ParseHand(j, source));
  }
  if (j.contains("objects")) {
    const json& objects = j.at("objects");
    if (!objects.is_array()) throw std::invalid_argument(source + ": \"objects\" must be a list");
    for (size_t i = 0; i < objects.size(); ++i) {
      r.objects.push_back(ParseObject(objects[i], source + " objects[" + std::to_string(i) + "]"));
    }
  }
  if (r.hands.empty() && r.status.empty()) {
    throw std::invalid_argument(source + ": a record without \"keypoints_mm\" or \"hands\" needs a \"status\"");
  }
  return r;
}

json PoseRecordToJson(const PoseRecord& r) {
  json j = json::object();
  j["frame"] = r.frame;
  if (r.hands.size() == 1 && r.objects.empty()) {
    j.update(HandToJson(r.hands[0]));
    if (r.hands[0].side == Side::kLeft) j["side"] = "left";
  } else if (!r.hands.empty()) {
    json hands = json::array();
    for (const HandPoseRecord& h : r.hands) {
      json hj = HandToJson(h);
      hj["side"] = SideName(h.side);
      if (!h.status.empty()) hj["status"] = h.status;
      hands.push_back(std::move(hj));
    }
    j["hands"] = std::move(hands);
  }
  if (!r.objects.empty()) {
    json objects = json::array();
    for (const ObjectPoseRecord& o : r.objects) objects.push_back(ObjectToJson(o));
    j["objects"] = std::move(objects);
  }
  if (r.objective) j["objective"] = *r.objective;
  if (r.ms) j["ms"] = *r.ms;
  if (!r.status.empty()) j["status"] = r.status;
  return j;
}

std::vector<PoseRecord> ReadPoseRecords(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::vector<PoseRecord> records;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string source = path + ":" + std::to_string(number);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      throw std::runtime_error(source + ": invalid JSON: " + e.what());
    }
    try {
      records.push_back(ParsePoseRecord(j, source));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(e.what());
    }
  }
  if (records.empty()) throw std::runtime_error(path + ": no pose records (empty file)");
  std::stable_sort(records.begin(), records.end(),
                   [](const PoseRecord& a, const PoseRecord& b) { return a.frame < b.frame; });
  for (size_t i = 1; i < records.size(); ++i) {
    if (records[i].frame == records[i - 1].frame) {
      throw std::runtime_error(path + ": frame " + std::to_string(records[i].frame) + " appears more than once");
    }
  }
  return records;
}

PoseRecordWriter::PoseRecordWriter(const std::string& path) : file_(path) {}

void PoseRecordWriter::Write(const PoseRecord& record) { file_.Append(PoseRecordToJson(record).dump() + "\n"); }

void PoseRecordWriter::Commit() { file_.Commit(); }

void WritePoseRecords(const std::string& path, const std::vector<PoseRecord>& records) {
  PoseRecordWriter writer(path);
  for (const PoseRecord& r : records) writer.Write(r);
  writer.Commit();
}

PoseRecord MakePoseRecord(int frame, const HandModel& model, std::span<const double> params) {
  return MakePoseRecord(frame, std::span<const HandModel>(&model, 1), params);
}

PoseRecord MakePoseRecord(int frame, std::span<const HandModel> models, std::span<const double> params) {
  if (params.size() != models.size() * kHandParams) {
    throw std::invalid_argument("MakePoseRecord: " + std::to_string(params.size()) + " parameters for " +
                                std::to_string(models.size()) + " hands");
  }
  PoseRecord r;
  r.frame = frame;
  for (size_t k = 0; k < models.size(); ++k) {
    const auto p = params.subspan(k * kHandParams, kHandParams);
    HandPoseRecord hand;
    hand.side = models[k].side();
    hand.keypoints_mm = models[k].Keypoints(p);
    hand.params.assign(p.begin(), p.end());
    r.hands.push_back(std::move(hand));
  }
  return r;
}

PoseRecord TrackRecord(const TrackResult& result, int frame) {
  PoseRecord r;
  r.frame = frame;
  r.status = TrackStatusName(result.status);
  int hand_index = 0;  // the part's index among the hands (FitQuality's parts)
  for (const TrackedPart& part : result.parts) {
    const int h = part.kind == PartKind::kHand ? hand_index++ : -1;
    if (!part.has_pose) continue;
    if (part.kind == PartKind::kObject) {
      ObjectPoseRecord object;
      object.type = ObjectShapeName(part.object->shape);
      object.world_from_object = part.object->world_from_object;
      object.size_mm.assign(part.params.begin() + 7, part.params.end());
      r.objects.push_back(std::move(object));
      continue;
    }
    HandPoseRecord hand;
    hand.side = part.side;
    hand.keypoints_mm = part.keypoints_mm;
    hand.params = part.params;
    hand.status = TrackStatusName(part.status);
    if (h < static_cast<int>(result.quality.parts.size())) {
      hand.fit_explained = result.quality.explained();
      hand.fit_confirmed = result.quality.parts[h].precision();
      hand.fit_unexplained_core = result.quality.unexplained_core_fraction();
    }
    r.hands.push_back(std::move(hand));
  }
  if (result.has_pose()) r.objective = result.objective;
  return r;
}

}  // namespace mbtrack
