#include "replay/report/audit_mcap.h"

#include <nlohmann/json.hpp>

#include "replay/report/foxglove_messages.h"

namespace egotwin::replay {

namespace {

using nlohmann::json;

json figuresSchema() {
  const json integer = {{"type", "integer"}}, number = {{"type", "number"}};
  return {{"title", "egotwin.AuditFigures"},
          {"type", "object"},
          {"properties",
           {{"timestamp", {{"type", "object"}, {"properties", {{"sec", integer}, {"nsec", integer}}}}},
            {"mapping", {{"type", "string"}}},
            {"frame", integer},
            {"contacts", integer},
            {"max_depth_m", number},
            {"limit_excess_rad", number}}}};
}

}  // namespace

AuditMcap::AuditMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model)
    : model_(model), mcap_(path, std::move(model)) {}

void AuditMcap::add(const AuditedFrame& a) {
  if (a.mapping_index == 0) mcap_.add(a.frame);  // the robot, posed in the first mapping's targets
  auto it = channels_.find(a.mapping);
  if (it == channels_.end()) {
    Channels c;
    c.contacts =
        mcap_.channel("/audit/" + a.mapping + "/contacts", "foxglove.SceneUpdate", foxglove::sceneUpdateSchema());
    c.figures = mcap_.channel("/audit/" + a.mapping + "/figures", "egotwin.AuditFigures", figuresSchema());
    it = channels_.emplace(a.mapping, c).first;
  }
  const double t = a.frame.t;
  const std::uint64_t ns = foxglove::nanoseconds(t);
  buffer_.clear();
  const std::size_t overlapping = foxglove::appendContacts(buffer_, model_->link_name[0], a.contacts, ns);
  mcap_.write(it->second.contacts, t, buffer_);

  buffer_ = "{\"timestamp\":";
  foxglove::appendStamp(buffer_, ns);
  buffer_ += ",\"mapping\":" + json(a.mapping).dump() + ",\"frame\":" + std::to_string(a.frame.index) +
             ",\"contacts\":" + std::to_string(overlapping) + ",\"max_depth_m\":";
  foxglove::appendNumber(buffer_, a.max_depth);
  buffer_ += ",\"limit_excess_rad\":";
  foxglove::appendNumber(buffer_, a.limit_excess);
  buffer_ += "}";
  mcap_.write(it->second.figures, t, buffer_);
}

void AuditMcap::close() { mcap_.close(); }

}  // namespace egotwin::replay
