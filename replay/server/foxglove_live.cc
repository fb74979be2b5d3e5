#include "replay/server/foxglove_live.h"

#include <nlohmann/json.hpp>

#include <chrono>

#include "replay/report/foxglove_messages.h"

namespace egotwin::replay {

namespace fg = foxglove;
using nlohmann::json;

struct FoxgloveLive::Client {
  mg_connection* conn = nullptr;
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::pair<std::string, bool>> outbox;  // (frame, binary)
  bool closed = false;
  std::map<std::uint32_t, std::uint32_t> subscriptions;  // id -> channel (under FoxgloveLive::m_)
  std::thread sender;
};

namespace {

std::uint64_t wallNs() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

}  // namespace

FoxgloveLive::FoxgloveLive(std::size_t outbox_messages) : outbox_limit_(outbox_messages) {}

FoxgloveLive::~FoxgloveLive() {
  std::map<const mg_connection*, std::shared_ptr<Client>> clients;
  {
    std::lock_guard<std::mutex> lock(m_);
    clients.swap(clients_);
  }
  for (auto& [conn, c] : clients) {
    {
      std::lock_guard<std::mutex> lock(c->m);
      c->closed = true;
    }
    c->cv.notify_all();
    if (c->sender.joinable()) c->sender.join();
  }
}

std::string FoxgloveLive::dataFrame(std::uint32_t subscription, std::uint64_t ns, std::string_view payload) {
  std::string f(13, '\0');
  f[0] = 0x01;  // Message Data
  for (int i = 0; i < 4; ++i) f[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) f[5 + i] = static_cast<char>((ns >> (8 * i)) & 0xff);
  f.append(payload);
  return f;
}

std::string FoxgloveLive::advertiseJson(const std::map<std::uint32_t, Channel>& channels) {
  json list = json::array();
  for (const auto& [id, c] : channels)
    list.push_back({{"id", id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  return json({{"op", "advertise"}, {"channels", list}}).dump();
}

void FoxgloveLive::send(Client& c, std::string frame, bool binary) {
  {
    std::lock_guard<std::mutex> lock(c.m);
    if (c.closed) return;
    if (c.outbox.size() >= outbox_limit_) {
      c.outbox.pop_front();  // the oldest goes: a live view wants the newest
      ++dropped_;
    }
    c.outbox.emplace_back(std::move(frame), binary);
  }
  c.cv.notify_one();
}

void FoxgloveLive::connected(mg_connection* conn) {
  auto c = std::make_shared<Client>();
  c->conn = conn;
  c->sender = std::thread([this, c] {
    std::unique_lock<std::mutex> lock(c->m);
    while (true) {
      c->cv.wait(lock, [&] { return c->closed || !c->outbox.empty(); });
      if (c->closed) return;
      auto [frame, binary] = std::move(c->outbox.front());
      c->outbox.pop_front();
      lock.unlock();
      const int opcode = binary ? MG_WEBSOCKET_OPCODE_BINARY : MG_WEBSOCKET_OPCODE_TEXT;
      const bool ok = mg_websocket_write(c->conn, opcode, frame.data(), frame.size()) > 0;
      lock.lock();
      if (!ok) {
        c->closed = true;
        return;
      }
      ++sent_;
    }
  });
  std::string advertised;
  {
    std::lock_guard<std::mutex> lock(m_);
    clients_[conn] = c;
    advertised = advertiseJson(channels_);
  }
  send(*c,
       json({{"op", "serverInfo"},
             {"name", "egotwin"},
             {"capabilities", json::array()},
             {"metadata", {{"streams", "the live teleop streams of /v1/stream, as /streams/<n>/..."}}},
             {"sessionId", std::to_string(wallNs())}})
           .dump(),
       false);
  send(*c, advertised, false);  // at least one advertise, even with no channels yet
}

void FoxgloveLive::received(mg_connection* conn, std::string_view text) {
  std::shared_ptr<Client> c;
  {
    std::lock_guard<std::mutex> lock(m_);
    const auto it = clients_.find(conn);
    if (it == clients_.end()) return;
    c = it->second;
  }
  auto status = [&](int level, const std::string& message) {
    send(*c, json({{"op", "status"}, {"level", level}, {"message", message}}).dump(), false);
  };
  json m;
  try {
    m = json::parse(text);
  } catch (const json::exception& e) {
    return status(2, std::string("not JSON: ") + e.what());
  }
  const std::string op = m.is_object() && m.contains("op") && m["op"].is_string() ? m["op"].get<std::string>() : "";
  std::vector<std::string> described;  // description messages owed to new subscriptions
  std::vector<std::uint32_t> described_ids;
  if (op == "subscribe" && m.contains("subscriptions") && m["subscriptions"].is_array()) {
    std::lock_guard<std::mutex> lock(m_);
    for (const json& s : m["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
          !s["channelId"].is_number_unsigned())
        continue;
      const auto id = s["id"].get<std::uint32_t>(), channel = s["channelId"].get<std::uint32_t>();
      const auto ch = channels_.find(channel);
      if (ch == channels_.end() || c->subscriptions.count(id)) continue;
      c->subscriptions[id] = channel;
      const Stream& st = streams_.at(ch->second.stream);
      if (channel == st.description_channel) {
        described.push_back(st.description);
        described_ids.push_back(id);
      }
    }
  } else if (op == "unsubscribe" && m.contains("subscriptionIds") && m["subscriptionIds"].is_array()) {
    std::lock_guard<std::mutex> lock(m_);
    for (const json& id : m["subscriptionIds"])
      if (id.is_number_unsigned()) c->subscriptions.erase(id.get<std::uint32_t>());
  } else {
    return status(1, "'" + op + "' is not supported here (subscribe and unsubscribe are)");
  }
  for (std::size_t i = 0; i < described.size(); ++i) send(*c, dataFrame(described_ids[i], wallNs(), described[i]), true);
}

void FoxgloveLive::disconnected(const mg_connection* conn) {
  std::shared_ptr<Client> c;
  {
    std::lock_guard<std::mutex> lock(m_);
    const auto it = clients_.find(conn);
    if (it == clients_.end()) return;
    c = it->second;
    clients_.erase(it);
  }
  {
    std::lock_guard<std::mutex> lock(c->m);
    c->closed = true;
  }
  c->cv.notify_all();
  if (c->sender.joinable()) c->sender.join();
}

std::size_t FoxgloveLive::clients() const {
  std::lock_guard<std::mutex> lock(m_);
  return clients_.size();
}

std::uint32_t FoxgloveLive::addChannel(int stream, const std::string& topic, const std::string& schema_name,
                                       const std::string& schema, std::map<std::uint32_t, Channel>& batch) {
  const std::uint32_t id = next_channel_++;
  channels_[id] = Channel{topic, schema_name, schema, stream};
  batch[id] = channels_[id];
  return id;
}

void FoxgloveLive::advertiseToAll(const std::map<std::uint32_t, Channel>& batch) {
  const std::string text = advertiseJson(batch);
  for (auto& [conn, c] : clients_) send(*c, text, false);
}

std::vector<std::pair<std::shared_ptr<FoxgloveLive::Client>, std::uint32_t>> FoxgloveLive::subscribers(
    std::uint32_t channel) const {
  std::vector<std::pair<std::shared_ptr<Client>, std::uint32_t>> out;
  for (const auto& [conn, c] : clients_)
    for (const auto& [id, ch] : c->subscriptions)
      if (ch == channel) out.emplace_back(c, id);
  return out;
}

int FoxgloveLive::addStream(std::shared_ptr<const twin::RobotModel> model) { return addSource(std::move(model), ""); }

int FoxgloveLive::addSource(std::shared_ptr<const twin::RobotModel> model, const std::string& topic_prefix) {
  std::lock_guard<std::mutex> lock(m_);
  const int n = next_stream_++;
  Stream& s = streams_[n];
  s.model = model;
  s.data = std::make_unique<twin::KinematicsData>(*model);
  s.names = fg::jointNames(*model);
  s.description = fg::robotDescription(*model);
  const std::string prefix = topic_prefix.empty() ? "/streams/" + std::to_string(n) : topic_prefix;
  s.prefix = prefix;
  std::map<std::uint32_t, Channel> batch;
  s.description_channel =
      addChannel(n, prefix + "/robot_description", "std_msgs/String", fg::stringSchema().dump(), batch);
  s.tf = addChannel(n, prefix + "/tf", "foxglove.FrameTransforms", fg::frameTransformsSchema().dump(), batch);
  s.targets = addChannel(n, prefix + "/joint_targets", "sensor_msgs/JointState", fg::jointStateSchema().dump(), batch);
  s.contacts = addChannel(n, prefix + "/contacts", "foxglove.SceneUpdate", fg::sceneUpdateSchema().dump(), batch);
  advertiseToAll(batch);
  return n;
}

void FoxgloveLive::publish(int stream, const Eigen::VectorXd& q, const std::vector<twin::LinkPairDistance>& contacts) {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = streams_.find(stream);
  if (it == streams_.end()) return;
  Stream& s = it->second;
  const auto tf = subscribers(s.tf), targets = subscribers(s.targets), marks = subscribers(s.contacts);
  if (tf.empty() && targets.empty() && marks.empty()) return;  // no work while nobody watches
  const std::uint64_t ns = wallNs();
  std::string payload;
  if (!tf.empty()) {
    twin::forwardKinematics(*s.model, q, *s.data);
    fg::appendFrameTransforms(payload, *s.model, *s.data, ns);
    for (const auto& [c, id] : tf) send(*c, dataFrame(id, ns, payload), true);
  }
  if (!targets.empty()) {
    payload.clear();
    fg::appendJointState(payload, s.names, q, ns);
    for (const auto& [c, id] : targets) send(*c, dataFrame(id, ns, payload), true);
  }
  if (!marks.empty()) {
    payload.clear();
    fg::appendContacts(payload, s.model->link_name[0], contacts, ns);
    for (const auto& [c, id] : marks) send(*c, dataFrame(id, ns, payload), true);
  }
}

void FoxgloveLive::publishImage(int stream, const std::string& camera, const std::string& jpeg) {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = streams_.find(stream);
  if (it == streams_.end()) return;
  Stream& s = it->second;
  auto ch = s.images.find(camera);
  if (ch == s.images.end()) {
    std::map<std::uint32_t, Channel> batch;
    ch = s.images
             .emplace(camera, addChannel(stream, s.prefix + "/camera/" + camera + "/image",
                                         "foxglove.CompressedImage", fg::compressedImageSchema().dump(), batch))
             .first;
    advertiseToAll(batch);
  }
  const auto subs = subscribers(ch->second);
  if (subs.empty()) return;
  const std::uint64_t ns = wallNs();
  const std::string payload = fg::compressedImage(camera, jpeg, ns);
  for (const auto& [c, id] : subs) send(*c, dataFrame(id, ns, payload), true);
}

void FoxgloveLive::removeStream(int stream) {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = streams_.find(stream);
  if (it == streams_.end()) return;
  json ids = json::array();
  for (auto ch = channels_.begin(); ch != channels_.end();)
    if (ch->second.stream == stream) {
      ids.push_back(ch->first);
      for (auto& [conn, c] : clients_)
        for (auto sub = c->subscriptions.begin(); sub != c->subscriptions.end();)
          sub = sub->second == ch->first ? c->subscriptions.erase(sub) : std::next(sub);
      ch = channels_.erase(ch);
    } else {
      ++ch;
    }
  streams_.erase(it);
  const std::string text = json({{"op", "unadvertise"}, {"channelIds", ids}}).dump();
  for (auto& [conn, c] : clients_) send(*c, text, false);
}

}  // namespace egotwin::replay
