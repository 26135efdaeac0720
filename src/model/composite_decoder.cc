#include "mbtrack/model/composite_decoder.h"

#include <stdexcept>
#include <string>

namespace mbtrack {

CompositeDecoder::CompositeDecoder(std::vector<std::shared_ptr<const Decoder>> children) {
  if (children.empty()) throw std::invalid_argument("CompositeDecoder: no children");
  int next_skin = 1;
  int next_other = kNonSkinLabelBit | 1;
  for (auto& decoder : children) {
    if (!decoder) throw std::invalid_argument("CompositeDecoder: null child");
    Child c;
    c.param_offset = num_params_;
    c.primitive_offset = num_primitives_;
    c.sphere_offset = num_spheres_;
    for (const LabelInfo& info : decoder->Labels()) {
      int& next = info.skin() ? next_skin : next_other;
      const int limit = info.skin() ? (kNonSkinLabelBit - 1) : kMaxLabel;
      if (next > limit) throw std::invalid_argument("CompositeDecoder: too many labels");
      c.label_map[info.label] = static_cast<std::uint8_t>(next++);
    }
    num_params_ += decoder->num_params();
    num_primitives_ += decoder->num_primitives();
    num_spheres_ += decoder->num_spheres();
    c.decoder = std::move(decoder);
    children_.push_back(std::move(c));
  }
}

Bounds CompositeDecoder::ParamBounds() const {
  Bounds b;
  for (const Child& c : children_) b.Append(c.decoder->ParamBounds());
  return b;
}

std::vector<std::string> CompositeDecoder::ParamNames() const {
  std::vector<std::string> names;
  for (size_t i = 0; i < children_.size(); ++i) {
    for (const std::string& n : children_[i].decoder->ParamNames()) {
      names.push_back(std::to_string(i) + "." + n);
    }
  }
  return names;
}

std::vector<LabelInfo> CompositeDecoder::Labels() const {
  std::vector<LabelInfo> labels;
  for (const Child& c : children_) {
    for (LabelInfo info : c.decoder->Labels()) {
      info.label = c.label_map[info.label];
      labels.push_back(std::move(info));
    }
  }
  return labels;
}

void CompositeDecoder::Decode(std::span<const double> params, std::span<Primitive> out) const {
  DecodeWithSpheres(params, out, {});
}

void CompositeDecoder::DecodeWithSpheres(std::span<const double> params, std::span<Primitive> out,
                                         std::span<Sphere> spheres) const {
  if (!spheres.empty() && spheres.size() < static_cast<size_t>(num_spheres_)) {
    throw std::invalid_argument("DecodeWithSpheres: room for fewer than " + std::to_string(num_spheres_) + " spheres");
  }
  for (const Child& c : children_) {
    auto child_out = out.subspan(c.primitive_offset, c.decoder->num_primitives());
    const auto child_params = params.subspan(c.param_offset, c.decoder->num_params());
    if (spheres.empty()) {
      c.decoder->Decode(child_params, child_out);
    } else {
      c.decoder->DecodeWithSpheres(child_params, child_out, spheres.subspan(c.sphere_offset, c.decoder->num_spheres()));
    }
    for (Primitive& p : child_out) p.label = c.label_map[p.label];
  }
}

}  // namespace mbtrack
