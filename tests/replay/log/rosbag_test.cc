// ROS 2 messages and bags: CDR bytes built here by the rules of XCDR1
// (alignment from the end of the encapsulation header, little- and
// big-endian), decoded by replay/log/ros_message.h; a bag written with our
// own MCAP writer and imported; the robot's joints through the native log.
// Bags written by `rosbags` are read in RosbagsReadBack
// (tests/replay/log/rosbag_check.py).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "replay/log/importers.h"
#include "replay/log/log_io.h"
#include "replay/log/mcap_reader.h"
#include "replay/log/ros_message.h"
#include "replay/log/rosbag.h"
#include "replay/report/mcap_writer.h"
#include "tests/support/temp_dir.h"
#include "twin/errors.h"

namespace egotwin::replay {
namespace {

// CDR bytes, built field by field.
class Cdr {
 public:
  explicit Cdr(bool big_endian = false) : big_(big_endian) { bytes_ = std::string("\0", 1) + (big_ ? '\0' : '\1') + std::string(2, '\0'); }
  template <typename T>
  Cdr& put(T v) {
    while ((bytes_.size() - 4) % sizeof(T)) bytes_ += '\0';
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_) std::reverse(b, b + sizeof(T));
    bytes_.append(b, sizeof(T));
    return *this;
  }
  Cdr& text(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_ += s;
    bytes_ += '\0';
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_;
  std::string bytes_;
};

std::string jointState(bool big_endian, std::int32_t sec, std::uint32_t nsec, const std::vector<std::string>& names,
                       const std::vector<double>& q) {
  Cdr c(big_endian);
  c.put<std::int32_t>(sec).put<std::uint32_t>(nsec).text("base");
  c.put<std::uint32_t>(static_cast<std::uint32_t>(names.size()));
  for (const auto& n : names) c.text(n);
  c.put<std::uint32_t>(static_cast<std::uint32_t>(q.size()));
  for (double v : q) c.put<double>(v);  // aligned to 8 after the names
  c.put<std::uint32_t>(0).put<std::uint32_t>(0);  // no velocity, no effort
  return c.bytes();
}

TEST(RosMessage, JointStateDecodesInBothByteOrdersWithEightByteAlignment) {
  const ros::RosTypeRegistry types;
  for (const bool big : {false, true}) {
    const auto msg = types.decode("sensor_msgs/msg/JointState", jointState(big, 12, 345, {"a", "bc"}, {0.5, -1.25}));
    EXPECT_EQ(msg["header"]["stamp"]["sec"].asNumber(), 12);
    EXPECT_EQ(msg["header"]["stamp"]["nanosec"].asNumber(), 345);
    EXPECT_EQ(msg["header"]["frame_id"].asText(), "base");
    ASSERT_EQ(msg["name"].asArray().size(), 2u);
    EXPECT_EQ(msg["name"].asArray()[1].asText(), "bc");
    ASSERT_EQ(msg["position"].asArray().size(), 2u);
    EXPECT_EQ(msg["position"].asArray()[0].asNumber(), 0.5) << (big ? "big" : "little") << "-endian";
    EXPECT_EQ(msg["position"].asArray()[1].asNumber(), -1.25);
    EXPECT_TRUE(msg["velocity"].asArray().empty());
  }
}

TEST(RosMessage, RefusesBytesThatEndEarlyAndCountsBeyondTheMessage) {
  const ros::RosTypeRegistry types;
  const std::string whole = jointState(false, 1, 2, {"a"}, {1.0});
  try {
    types.decode("sensor_msgs/msg/JointState", whole.substr(0, whole.size() - 12));
    FAIL() << "decoded a cut message";
  } catch (const ros::RosError& e) {
    EXPECT_NE(std::string(e.what()).find("position"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ends early"), std::string::npos) << e.what();
  }
  // A name count of 2^31 in a 40-byte message: refused before any allocation.
  Cdr c;
  c.put<std::int32_t>(0).put<std::uint32_t>(0).text("").put<std::uint32_t>(0x80000000u);
  EXPECT_THROW(types.decode("sensor_msgs/msg/JointState", c.bytes()), ros::RosError);
  EXPECT_THROW(types.decode("sensor_msgs/msg/JointState", std::string("\0\x07\0\0", 4)), ros::RosError)
      << "XCDR2 is not plain CDR";
  EXPECT_THROW(types.decode("no_pkg/msg/Nothing", whole), ros::RosError);
}

TEST(RosMessage, EmbeddedDefinitionsWithSectionsConstantsAndFixedArrays) {
  ros::RosTypeRegistry types;
  types.addDefinition("lab_msgs/msg/Grip",
                      "# a comment line\n"
                      "int32 MODE_OPEN=0\n"
                      "uint8 mode  # trailing comment\n"
                      "float32[3] force\n"
                      "string<=8 tag\n"
                      "Finger[] fingers\n"
                      "=====\n"
                      "MSG: lab_msgs/Finger\n"
                      "float64 angle 0.0\n"
                      "bool touching\n");
  Cdr c;
  c.put<std::uint8_t>(2).put<float>(1.5f).put<float>(2.5f).put<float>(-3.0f).text("pinch");
  c.put<std::uint32_t>(2).put<double>(0.25).put<std::uint8_t>(1).put<double>(-0.5).put<std::uint8_t>(0);
  const auto msg = types.decode("lab_msgs/Grip", c.bytes());
  EXPECT_EQ(msg["mode"].asNumber(), 2);
  ASSERT_EQ(msg["force"].asArray().size(), 3u);
  EXPECT_EQ(msg["force"].asArray()[2].asNumber(), -3.0);
  EXPECT_EQ(msg["tag"].asText(), "pinch");
  ASSERT_EQ(msg["fingers"].asArray().size(), 2u);
  EXPECT_EQ(msg["fingers"].asArray()[1]["angle"].asNumber(), -0.5);
  EXPECT_EQ(msg["fingers"].asArray()[0]["touching"].asNumber(), 1);
  EXPECT_EQ(msg.find("MODE_OPEN"), nullptr) << "constants are not fields";
}

// A one-topic bag written with the project's MCAP writer (the ros2 profile,
// the definition as the schema), as a bare .mcap file.
std::string writeJointBag(const test::TempDir& dir, int n) {
  const std::string path = (dir.path() / "joints.mcap").string();
  McapWriter w(path, "ros2");
  const auto schema = w.addSchema("sensor_msgs/msg/JointState", "ros2msg",
                                  "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
                                  "float64[] effort\n");
  const auto channel = w.addChannel("/joint_states", schema, "cdr");
  for (int i = 0; i < n; ++i) {
    const std::uint64_t ns = 1'000'000'000ull * 100 + 10'000'000ull * static_cast<unsigned>(i);
    w.write(channel, ns,
            jointState(false, static_cast<std::int32_t>(ns / 1'000'000'000), static_cast<std::uint32_t>(ns % 1'000'000'000),
                       {"left_arm_joint1", "left_arm_joint2"}, {0.01 * i, -0.02 * i}));
  }
  w.close();
  return path;
}

TEST(Rosbag2Import, JointStatesOfAnMcapBagBecomeTheRobotStream) {
  test::TempDir dir;
  const std::string bag = writeJointBag(dir, 50);
  const RosBag opened(bag);
  ASSERT_EQ(opened.topics().size(), 1u);
  EXPECT_EQ(opened.storage(), "mcap");
  EXPECT_EQ(opened.topics()[0].messages, 50u);
  EXPECT_EQ(opened.topics()[0].definition_encoding, "ros2msg");

  const TeleopLog log = importLog(bag, ImportFormat::kRosbag2);  // the default map: /joint_states
  ASSERT_EQ(log.robot_state.names, (std::vector<std::string>{"left_arm_joint1", "left_arm_joint2"}));
  ASSERT_EQ(log.robot_state.samples.size(), 50u);
  EXPECT_NEAR(log.robot_state.samples[49].t, 0.49, 1e-12);
  EXPECT_DOUBLE_EQ(log.robot_state.samples[49].position[1], -0.02 * 49);

  // Through the native log and back, in both encodings.
  for (const char* name : {"robot.jsonl", "robot.csv"}) {
    const std::string path = (dir.path() / name).string();
    writeLog(log, path);
    const TeleopLog back = readLog(path);
    EXPECT_EQ(back.robot_state.names, log.robot_state.names) << name;
    ASSERT_EQ(back.robot_state.samples.size(), 50u) << name;
    for (std::size_t i = 0; i < 50; ++i) {
      EXPECT_EQ(back.robot_state.samples[i].t, log.robot_state.samples[i].t);
      EXPECT_EQ(back.robot_state.samples[i].position, log.robot_state.samples[i].position);
    }
  }
}

TEST(Rosbag2Import, ACutMcapFileReadsToItsLastWholeRecord) {
  test::TempDir dir;
  const std::string bag = writeJointBag(dir, 50);
  std::ifstream in(bag, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cut = dir.write("cut.mcap", bytes.substr(0, bytes.size() / 2));
  std::size_t messages = 0;
  bool truncated = false;
  McapVisitor v;
  v.message = [&](std::uint16_t, std::uint64_t, std::string_view) { ++messages; };
  readMcap(cut, v, &truncated);
  EXPECT_TRUE(truncated);
  EXPECT_GT(messages, 10u);
  EXPECT_LT(messages, 50u);
  EXPECT_THROW(readMcap(dir.write("not.mcap", "hello"), v), std::runtime_error);
}

TEST(Rosbag2Import, TopicMapErrorsNameTheFileTheKeyAndTheBagsTopics) {
  test::TempDir dir;
  const std::string bag = writeJointBag(dir, 3);
  ImportOptions o;
  o.topic_map = dir.write("typo.yaml", "robot_state: /joint_states\nglove_lft: /glove\n");
  try {
    importLog(bag, ImportFormat::kRosbag2, o);
    FAIL() << "took an unknown key";
  } catch (const twin::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("typo.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("glove_lft"), std::string::npos) << e.what();
  }
  o.topic_map = dir.write("missing.yaml", "robot_state: /joint_states\nheadset: /quest/head\n");
  try {
    importLog(bag, ImportFormat::kRosbag2, o);
    FAIL() << "took a topic the bag lacks";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("/quest/head"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/joint_states (sensor_msgs/msg/JointState)"), std::string::npos)
        << e.what();
  }
}

TEST(Rosbag2Import, ABagsFilesStayInItsFolder) {
  test::TempDir dir;
  writeJointBag(dir, 3);
  for (const char* name : {"../joints.mcap", "/etc/hostname"}) {
    dir.write("bag/metadata.yaml", std::string("rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n"
                                               "  relative_file_paths: [") + name + "]\n");
    try {
      RosBag bag((dir.path() / "bag").string());
      FAIL() << "opened " << name;
    } catch (const twin::ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("not a file in the bag's folder"), std::string::npos) << e.what();
    }
  }
}

TEST(NativeLog, RobotStateNeedsItsJointsNamedFirstAndOnePositionEach) {
  const std::string meta = "{\"type\": \"meta\"}\n";
  EXPECT_THROW(parseLog(meta + "{\"type\": \"robot_state\", \"t\": 0, \"position\": [1]}\n", LogEncoding::kJsonLines,
                        "a.jsonl"),
               LogError);
  try {
    parseLog(meta + "{\"type\": \"robot_joints\", \"names\": [\"a\", \"b\"]}\n"
                    "{\"type\": \"robot_state\", \"t\": 0, \"position\": [1]}\n",
             LogEncoding::kJsonLines, "a.jsonl");
    FAIL();
  } catch (const LogError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("1 positions"), std::string::npos) << e.what();
  }
  const TeleopLog log = parseLog("0,robot_joints,a,b\n0.5,robot_state,1,2\n0.25,robot_state,3,4\n", LogEncoding::kCsv,
                                 "a.csv");
  ASSERT_EQ(log.robot_state.samples.size(), 2u);
  EXPECT_EQ(log.robot_state.samples[0].t, 0.25) << "sorted by time";
  EXPECT_EQ(log.robot_state.samples[0].position, (std::vector<double>{3, 4}));
}

}  // namespace
}  // namespace egotwin::replay
