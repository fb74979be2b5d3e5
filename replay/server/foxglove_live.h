// Foxglove's live WebSocket protocol (subprotocol foxglove.websocket.v1;
// github.com/foxglove/ws-protocol, docs/spec.md): a person opens Foxglove,
// connects to ws://host:port/ and watches the live teleop streams.
//
// Each open stream (/v1/stream) is advertised as the channels
//   /streams/<n>/robot_description  std_msgs/String (sent on subscribing)
//   /streams/<n>/tf                 foxglove.FrameTransforms of its targets
//   /streams/<n>/joint_targets      sensor_msgs/JointState
//   /streams/<n>/contacts           foxglove.SceneUpdate, its overlapping pairs
//   /streams/<n>/camera/<c>/image   foxglove.CompressedImage, where the stream renders frames
// and each running replay, audit or render job the same under /jobs/<id>/
// (its achieved q, the audit's contacts; at most 30 frames a second),
// JSON-encoded with JSON schemas (replay/report/foxglove_messages.h), and
// unadvertised when it closes. Messages carry the server's wall-clock time.
//
// A Foxglove client never slows a teleop stream: the stream only queues
// each message (and does the work of one only while someone subscribes);
// each client has its own sender thread and a bounded outbox whose oldest
// messages are dropped (and counted) when the client reads too slowly.
//
// Ports: in  CivetWeb's callbacks for a Foxglove connection; the streams'
//            opens, answers, frames and closes;
//        out text and binary WebSocket messages to each client.
// Called by the server (server.cc, stream_socket.cc).
#pragma once

#include <civetweb.h>

#include <Eigen/Core>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "twin/kinematics.h"
#include "twin/self_collision.h"

namespace egotwin::replay {

inline constexpr const char* kFoxgloveSubprotocol = "foxglove.websocket.v1";

class FoxgloveLive {
 public:
  explicit FoxgloveLive(std::size_t outbox_messages = 256);
  ~FoxgloveLive();
  FoxgloveLive(const FoxgloveLive&) = delete;
  FoxgloveLive& operator=(const FoxgloveLive&) = delete;

  // A client: serverInfo and the channels there are, then its subscriptions.
  void connected(mg_connection* conn);
  // A text message from it (subscribe, unsubscribe; others are answered
  // with a status message saying they are not supported).
  void received(mg_connection* conn, std::string_view text);
  void disconnected(const mg_connection* conn);

  // A teleop stream: returns its number n (its topics' /streams/<n>/).
  int addStream(std::shared_ptr<const twin::RobotModel> model);
  // Any other source of robot frames (a running job), its topics under `prefix`.
  int addSource(std::shared_ptr<const twin::RobotModel> model, const std::string& prefix);
  // Its answer to a sample (or a job's frame): q (rad, nq) and the pairs found overlapping.
  void publish(int stream, const Eigen::VectorXd& q, const std::vector<twin::LinkPairDistance>& contacts);
  // A rendered frame of one of its cameras, JPEG bytes.
  void publishImage(int stream, const std::string& camera, const std::string& jpeg);
  void removeStream(int stream);

  std::size_t clients() const;
  std::size_t sent() const { return sent_; }
  std::size_t dropped() const { return dropped_; }

 private:
  struct Client;
  struct Channel {
    std::string topic, schema_name, schema;
    int stream = 0;
  };
  struct Stream {
    std::shared_ptr<const twin::RobotModel> model;
    std::unique_ptr<twin::KinematicsData> data;
    std::string prefix, names, description;  // prefix: its topics' ("/streams/<n>", "/jobs/<id>")
    std::uint32_t description_channel = 0, tf = 0, targets = 0, contacts = 0;
    std::map<std::string, std::uint32_t> images;  // by camera
  };
  // A new channel, added to `batch` for one advertise message (under m_).
  std::uint32_t addChannel(int stream, const std::string& topic, const std::string& schema_name,
                           const std::string& schema, std::map<std::uint32_t, Channel>& batch);
  void advertiseToAll(const std::map<std::uint32_t, Channel>& batch);  // under m_
  // The clients subscribed to `channel`, with their subscription ids (under m_).
  std::vector<std::pair<std::shared_ptr<Client>, std::uint32_t>> subscribers(std::uint32_t channel) const;
  void send(Client& c, std::string frame, bool binary);
  static std::string dataFrame(std::uint32_t subscription, std::uint64_t ns, std::string_view payload);
  static std::string advertiseJson(const std::map<std::uint32_t, Channel>& channels);

  const std::size_t outbox_limit_;
  mutable std::mutex m_;
  std::map<const mg_connection*, std::shared_ptr<Client>> clients_;
  std::map<std::uint32_t, Channel> channels_;
  std::map<int, Stream> streams_;
  std::uint32_t next_channel_ = 1;
  int next_stream_ = 1;
  std::atomic<std::size_t> sent_{0}, dropped_{0};
};

}  // namespace egotwin::replay
