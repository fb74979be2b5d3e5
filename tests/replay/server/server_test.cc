// `egotwin serve` as a separate process on an ephemeral loopback port,
// driven by real clients: curl for HTTP, python3-websockets for the stream
// (tests/support/stream_client.py).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "replay/server/stream_session.h"
#if EGOTWIN_HAVE_EGL
#include "tests/support/egl_support.h"
#endif
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string quote(const std::string& s) { return "'" + s + "'"; }

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One `egotwin serve` child, its output in a file; the port from its banner.
class ServerProcess {
 public:
  ServerProcess(const fs::path& dir, const std::string& args) : log_(dir / ("serve-" + std::to_string(++count_) + ".log")) {
    const std::string cmd = "exec " + quote(test::egotwinBinary()) + " serve --listen 127.0.0.1:0 " + args + " > " +
                            quote(log_.string()) + " 2>&1";
    pid_ = fork();
    if (pid_ == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const std::regex banner("listening on http://127\\.0\\.0\\.1:([0-9]+)");
    for (int i = 0; i < 600 && port_ == 0; ++i) {  // up to 60 s
      std::smatch m;
      const std::string text = readFile(log_);
      if (std::regex_search(text, m, banner)) port_ = std::stoi(m[1]);
      else if (waitpid(pid_, nullptr, WNOHANG) == pid_) break;
      else std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  ~ServerProcess() {
    if (pid_ > 0) stop(SIGKILL);
  }
  int port() const { return port_; }
  std::string url(const std::string& path) const { return "http://127.0.0.1:" + std::to_string(port_) + path; }
  std::string output() const { return readFile(log_); }
  // Sends the signal and waits for the exit; returns the exit status (-1: killed).
  int stop(int sig) {
    if (pid_ <= 0) return -1;
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  static inline int count_ = 0;
  fs::path log_;
  pid_t pid_ = -1;
  int port_ = 0;
};

struct Reply {
  int status = 0;
  std::string body;
  json j() const { return json::parse(body); }
};

// curl; extra: more curl arguments (method, data, headers).
Reply curl(const std::string& url, const std::string& extra = "") {
  test::TempDir tmp;
  const fs::path body = tmp.path() / "body";
  std::string out;
  test::run("curl -s --path-as-is -m 60 -o " + quote(body.string()) + " -w '%{http_code}' " + extra + " " + quote(url),
            out);
  Reply r;
  try {
    r.status = std::stoi(out);
  } catch (const std::exception&) {
    r.status = -1;
  }
  r.body = readFile(body);
  return r;
}

Reply postJob(const ServerProcess& s, const json& request, const std::string& extra = "") {
  test::TempDir tmp;
  const std::string file = tmp.write("req.json", request.dump());
  return curl(s.url("/v1/jobs"), "-X POST -H 'Content-Type: application/json' --data-binary @" + quote(file) + " " + extra);
}

// Polls a job until it is finished (or 180 s pass); returns its last view.
json waitFinished(const ServerProcess& s, const std::string& id, const std::string& extra = "") {
  json j;
  for (int i = 0; i < 1800; ++i) {
    const Reply r = curl(s.url("/v1/jobs/" + id), extra);
    if (r.status != 200) return {{"status", r.status}, {"body", r.body}};
    j = r.j();
    const std::string state = j["state"];
    if (state == "done" || state == "failed" || state == "cancelled") return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return j;
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string out;
    if (test::run("command -v curl", out) != 0) GTEST_SKIP() << "curl not installed";
    fs::create_directories(data_ / "logs");
    ASSERT_EQ(test::run(quote(test::egotwinBinary()) + " synth-log --duration 1 --out " +
                            quote((data_ / "logs/short.jsonl").string()),
                        out),
              0)
        << out;
  }
  std::string serveArgs(const std::string& more = "") const {
    return "--data-root " + quote(data_.string()) + " --state-dir " + quote(state_.string()) + " " + more;
  }
  test::TempDir dir_;
  fs::path data_ = dir_.path() / "data";
  fs::path state_ = dir_.path() / "state";
};

TEST_F(ServerTest, JobLifecycleRunsTheCliReplay) {
  ServerProcess s(dir_.path(), serveArgs("--workers 1"));
  ASSERT_GT(s.port(), 0) << s.output();
  EXPECT_EQ(curl(s.url("/v1/health")).j()["status"], "ok");
  const Reply robots = curl(s.url("/v1/robots"));
  ASSERT_EQ(robots.status, 200);
  EXPECT_NE(robots.body.find("r1pro_tesollo"), std::string::npos) << robots.body;

  const Reply submitted = postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}, {"robot", "r1pro_tesollo"},
                                      {"options", {{"no_physics", true}}}});
  ASSERT_EQ(submitted.status, 201) << submitted.body;
  const std::string id = submitted.j()["id"];
  const json done = waitFinished(s, id);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["progress"], 1.0);
  EXPECT_TRUE(done["error"].is_null());
  const auto artifacts = done["artifacts"].get<std::vector<std::string>>();
  for (const char* f : {"summary.json", "trajectory.csv", "wrists.csv", "actions.csv", "log.txt"})
    EXPECT_NE(std::find(artifacts.begin(), artifacts.end(), f), artifacts.end()) << f;
  const Reply summary = curl(s.url("/v1/jobs/" + id + "/artifacts/summary.json"));
  ASSERT_EQ(summary.status, 200);
  EXPECT_EQ(summary.j()["frames"], 101);

  // The same bytes as the command line's replay of the same log.
  std::string out;
  const fs::path cli = dir_.path() / "cli";
  ASSERT_EQ(test::run(quote(test::egotwinBinary()) + " replay " + quote((data_ / "logs/short.jsonl").string()) +
                          " --robot r1pro_tesollo --no-physics --out " + quote(cli.string()),
                      out),
            0)
      << out;
  EXPECT_EQ(curl(s.url("/v1/jobs/" + id + "/artifacts/trajectory.csv")).body, readFile(cli / "trajectory.csv"));
  EXPECT_NE(curl(s.url("/v1/jobs/" + id + "/artifacts/log.txt")).body.find("replayed 101 frames"), std::string::npos);

  const Reply list = curl(s.url("/v1/jobs"));
  ASSERT_EQ(list.status, 200);
  EXPECT_EQ(list.j()["jobs"].size(), 1u);
  const Reply metrics = curl(s.url("/metrics"));
  EXPECT_NE(metrics.body.find("egotwin_jobs{state=\"done\"} 1"), std::string::npos) << metrics.body;
  EXPECT_EQ(curl(s.url("/v1/jobs/" + id + "/artifacts/nothing.csv")).status, 404);
  EXPECT_EQ(curl(s.url("/v1/jobs/nosuchjob")).status, 404);
  EXPECT_EQ(curl(s.url("/v1/nowhere")).status, 404);
  EXPECT_EQ(curl(s.url("/v1/health"), "-X DELETE").status, 405);

  // An audit job runs too, with its own files.
  const Reply audit = postJob(s, {{"kind", "audit"}, {"log", "logs/short.jsonl"}});
  ASSERT_EQ(audit.status, 201) << audit.body;
  const json audited = waitFinished(s, audit.j()["id"]);
  ASSERT_EQ(audited["state"], "done") << audited.dump();
  EXPECT_EQ(curl(s.url("/v1/jobs/" + audited["id"].get<std::string>() + "/artifacts/report.json")).j()["frames"], 101);
  EXPECT_EQ(s.stop(SIGTERM), 0) << s.output();
}

// A multipart upload (curl -F): the log is stored under the data root's
// uploads/ and replayed like a named one; malformed uploads are refused.
TEST_F(ServerTest, UploadedLogsAreStoredAndReplayed) {
  ServerProcess s(dir_.path(), serveArgs());
  ASSERT_GT(s.port(), 0) << s.output();
  const std::string log = (data_ / "logs/short.jsonl").string();
  test::TempDir tmp;
  const std::string spec = tmp.write("job.json", json({{"kind", "replay"}, {"options", {{"no_physics", true}}}}).dump());
  const Reply up = curl(s.url("/v1/jobs"), "-F " + quote("job=<" + spec) + " -F " + quote("log=@" + log + ";filename=my_take.jsonl"));
  ASSERT_EQ(up.status, 201) << up.body;
  const json done = waitFinished(s, up.j()["id"]);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(curl(s.url("/v1/jobs/" + done["id"].get<std::string>() + "/artifacts/summary.json")).j()["frames"], 101);
  // The stored copy is the uploaded file, byte for byte.
  int stored = 0;
  for (const auto& e : fs::recursive_directory_iterator(data_ / "uploads"))
    if (e.is_regular_file()) {
      ++stored;
      EXPECT_EQ(e.path().filename(), "my_take.jsonl");
      EXPECT_EQ(readFile(e.path()), readFile(log));
    }
  EXPECT_EQ(stored, 1);
  // A file name with a path, a log named in the job part, or a missing part: 400.
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-F " + quote("job=<" + spec) + " -F " + quote("log=@" + log + ";filename=../x.jsonl")).status, 400);
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-F " + quote("job=<" + spec) + " -F " + quote("log=@" + log + ";filename=x.exe")).status, 400);
  const std::string named = tmp.write("named.json", json({{"kind", "replay"}, {"log", "logs/short.jsonl"}}).dump());
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-F " + quote("job=<" + named) + " -F " + quote("log=@" + log)).status, 400);
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-F " + quote("log=@" + log)).status, 400);
  // A job refused after its upload was stored (an unknown kind) leaves nothing behind.
  const std::string unknown = tmp.write("unknown.json", json({{"kind", "dance"}}).dump());
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-F " + quote("job=<" + unknown) + " -F " + quote("log=@" + log)).status, 400);
  int left = 0;
  for (const auto& e : fs::recursive_directory_iterator(data_ / "uploads")) left += e.is_regular_file();
  EXPECT_EQ(left, 1) << "only the accepted job's upload";
  EXPECT_EQ(s.stop(SIGTERM), 0) << s.output();
}

TEST_F(ServerTest, CancelsQueuedAndRunningJobs) {
  std::string out;
  ASSERT_EQ(test::run(quote(test::egotwinBinary()) + " synth-log --duration 30 --out " +
                          quote((data_ / "logs/long.jsonl").string()),
                      out),
            0);
  ServerProcess s(dir_.path(), serveArgs("--workers 1"));
  ASSERT_GT(s.port(), 0) << s.output();
  const std::string running = postJob(s, {{"kind", "replay"}, {"log", "logs/long.jsonl"}}).j()["id"];
  const std::string queued = postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}}).j()["id"];
  // The queued one is cancelled at once.
  const Reply q = curl(s.url("/v1/jobs/" + queued), "-X DELETE");
  ASSERT_EQ(q.status, 200) << q.body;
  EXPECT_EQ(q.j()["state"], "cancelled");
  EXPECT_EQ(curl(s.url("/v1/jobs/" + queued), "-X DELETE").status, 409);
  // The running one stops at its next frame.
  for (int i = 0; i < 600 && curl(s.url("/v1/jobs/" + running)).j()["state"] != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(curl(s.url("/v1/jobs/" + running), "-X DELETE").status, 200);
  const json j = waitFinished(s, running);
  EXPECT_EQ(j["state"], "cancelled") << j.dump();
  EXPECT_LT(j["progress"].get<double>(), 1.0);
  EXPECT_EQ(curl(s.url("/v1/jobs/" + running + "/artifacts/summary.json")).status, 409);
}

TEST_F(ServerTest, SigtermLetsTheRunningJobFinish) {
  std::string out;
  ASSERT_EQ(test::run(quote(test::egotwinBinary()) + " synth-log --duration 10 --out " +
                          quote((data_ / "logs/ten.jsonl").string()),
                      out),
            0);
  std::string id;
  {
    ServerProcess s(dir_.path(), serveArgs("--workers 1"));
    ASSERT_GT(s.port(), 0) << s.output();
    id = postJob(s, {{"kind", "replay"}, {"log", "logs/ten.jsonl"}}).j()["id"];
    for (int i = 0; i < 600 && curl(s.url("/v1/jobs/" + id)).j()["state"] != "running"; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(s.stop(SIGTERM), 0) << s.output();
    EXPECT_NE(s.output().find("draining"), std::string::npos) << s.output();
  }
  ServerProcess s(dir_.path(), serveArgs("--workers 0"));
  ASSERT_GT(s.port(), 0) << s.output();
  EXPECT_EQ(curl(s.url("/v1/jobs/" + id)).j()["state"], "done");
}

TEST_F(ServerTest, RestartListsFinishedJobsAndQueuesUnfinishedOnes) {
  std::string done_id, queued_id;
  {
    ServerProcess s(dir_.path(), serveArgs("--workers 1"));
    ASSERT_GT(s.port(), 0) << s.output();
    done_id = postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}, {"options", {{"no_physics", true}}}})
                  .j()["id"];
    ASSERT_EQ(waitFinished(s, done_id)["state"], "done");
    EXPECT_EQ(s.stop(SIGTERM), 0) << s.output();
  }
  {
    // No workers: a job submitted now stays queued; then an unclean stop.
    ServerProcess s(dir_.path(), serveArgs("--workers 0"));
    ASSERT_GT(s.port(), 0) << s.output();
    const json listed = curl(s.url("/v1/jobs/" + done_id)).j();
    EXPECT_EQ(listed["state"], "done");
    EXPECT_EQ(curl(s.url("/v1/jobs/" + done_id + "/artifacts/summary.json")).j()["frames"], 101);
    queued_id = postJob(s, {{"kind", "audit"}, {"log", "logs/short.jsonl"}}).j()["id"];
    EXPECT_EQ(curl(s.url("/v1/jobs/" + queued_id)).j()["state"], "queued");
    s.stop(SIGKILL);
  }
  ServerProcess s(dir_.path(), serveArgs("--workers 1"));
  ASSERT_GT(s.port(), 0) << s.output();
  EXPECT_EQ(curl(s.url("/v1/jobs")).j()["jobs"].size(), 2u);
  EXPECT_EQ(waitFinished(s, queued_id)["state"], "done");
  EXPECT_EQ(curl(s.url("/v1/jobs/" + done_id)).j()["state"], "done");
}

#if EGOTWIN_HAVE_EGL
TEST_F(ServerTest, RenderJobWritesTheCameraImages) {
  EGOTWIN_REQUIRE_EGL();
  ServerProcess s(dir_.path(), serveArgs("--workers 1"));
  ASSERT_GT(s.port(), 0) << s.output();
  const Reply r = postJob(s, {{"kind", "render"},
                              {"log", "logs/short.jsonl"},
                              {"options", {{"duration", 0.3}, {"every", 10}, {"no_video", true}, {"cameras", "ego"}}}});
  ASSERT_EQ(r.status, 201) << r.body;
  const json done = waitFinished(s, r.j()["id"]);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["summary"]["frames"], 3);
  const Reply png = curl(s.url("/v1/jobs/" + done["id"].get<std::string>() + "/artifacts/ego_000000.png"));
  ASSERT_EQ(png.status, 200);
  EXPECT_EQ(png.body.substr(1, 3), "PNG");
}
#endif

TEST_F(ServerTest, TokenIsRequiredWhenConfigured) {
  {
    ServerProcess open(dir_.path(), serveArgs());
    ASSERT_GT(open.port(), 0) << open.output();
    EXPECT_EQ(curl(open.url("/v1/health")).status, 200);
  }
  const std::string token_file = dir_.write("token", "s3cret-token\n");
  ServerProcess s(dir_.path(), serveArgs("--token-file " + quote(token_file)));
  ASSERT_GT(s.port(), 0) << s.output();
  EXPECT_EQ(curl(s.url("/v1/health")).status, 401);
  EXPECT_EQ(curl(s.url("/v1/health"), "-H 'Authorization: Bearer wrong'").status, 401);
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-H 'Authorization: Bearer s3cret-token'").status, 200);
  EXPECT_EQ(curl(s.url("/metrics")).status, 401);
  EXPECT_EQ(postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}}).status, 401);
  EXPECT_EQ(postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}}, "-H 'Authorization: Bearer s3cret-token'").status,
            201);
}

TEST_F(ServerTest, PathsOutsideTheDataRootAreRefused) {
  const fs::path outside = dir_.path() / "outside.jsonl";
  fs::copy_file(data_ / "logs/short.jsonl", outside);
  fs::create_symlink(outside, data_ / "logs/escape.jsonl");
  fs::create_symlink(dir_.path(), data_ / "up");
  ServerProcess s(dir_.path(), serveArgs("--workers 0"));
  ASSERT_GT(s.port(), 0) << s.output();
  auto submit = [&](const std::string& log) { return postJob(s, {{"kind", "replay"}, {"log", log}}).status; };
  EXPECT_EQ(submit("../outside.jsonl"), 400);
  EXPECT_EQ(submit("logs/../../outside.jsonl"), 400);
  EXPECT_EQ(submit(outside.string()), 400);  // absolute
  EXPECT_EQ(submit("logs/escape.jsonl"), 403);
  EXPECT_EQ(submit("up/outside.jsonl"), 403);
  EXPECT_EQ(submit("logs/missing.jsonl"), 400);
  EXPECT_EQ(submit("logs/short.jsonl"), 201);
  // Files named through the robot or mapping are refused too.
  EXPECT_EQ(postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}, {"robot", "../../etc/robot.yaml"}}).status, 400);
  EXPECT_EQ(postJob(s, {{"kind", "replay"}, {"log", "logs/short.jsonl"}, {"options", {{"mapping", "/tmp/m.yaml"}}}})
                .status,
            400);
  // And artifact paths.
  const std::string id = curl(s.url("/v1/jobs")).j()["jobs"][0]["id"];
  EXPECT_EQ(curl(s.url("/v1/jobs/" + id + "/artifacts/../" + id + ".json")).status, 400);
  EXPECT_EQ(curl(s.url("/v1/jobs/" + id + "/artifacts/%2e%2e/%2e%2e/outside.jsonl")).status, 400);
}

// Every bad option value is a 400 naming the option and what it allows, as
// the command line refuses it (replay/commands/options.h).
TEST_F(ServerTest, BadOptionValuesAreRefusedNamingTheOption) {
  ServerProcess s(dir_.path(), serveArgs("--workers 0"));
  ASSERT_GT(s.port(), 0) << s.output();
  struct Case {
    const char* kind;
    json options;
    const char* expect;  // in the error body
  };
  const std::vector<Case> cases = {
      {"render", {{"overlay", "foo"}}, "options.overlay: 'foo' is not one of skeleton, none"},
      {"export", {{"overlay", "foo"}}, "options.overlay"},
      {"export", {{"format", "rosbag"}}, "options.format: 'rosbag' is not one of lerobot, lerobot-v2.1, aloha"},
      {"export", {{"embodiment", "cat"}}, "robot, human, both"},
      {"export", {{"fps", 0}}, "options.fps"},
      {"export", {{"fps", 12.5}}, "options.fps: expected a whole number"},
      {"export", {{"video_codec", "mpeg4"}}, "options.video_codec: 'mpeg4' is not one of auto, av1, h264"},
      {"replay", {{"hands", "three"}}, "options.hands: 'three' is not one of left, right, both"},
      {"audit", {{"hands", 2}}, "options.hands: expected one of left, right, both"},
      {"replay", {{"rate", 5000}}, "options.rate: expected 0 < rate <= 1000"},
      {"replay", {{"solver_iterations", 0}}, "options.solver_iterations"},
      {"render", {{"lod", 2}}, "options.lod: expected 0.01 <= lod <= 1"},
      {"render", {{"every", 0}}, "options.every"},
      {"render", {{"duration", -1}}, "options.duration"},
  };
  for (const Case& c : cases) {
    const Reply r = postJob(s, {{"kind", c.kind}, {"log", "logs/short.jsonl"}, {"options", c.options}});
    EXPECT_EQ(r.status, 400) << c.kind << " " << c.options.dump() << ": " << r.body;
    EXPECT_NE(r.body.find(c.expect), std::string::npos) << c.kind << " " << c.options.dump() << ": " << r.body;
  }
  EXPECT_EQ(postJob(s, {{"kind", "render"}, {"log", "logs/short.jsonl"}, {"options", {{"overlay", "none"}}}}).status, 201);
}

TEST_F(ServerTest, StaysHealthyAfterAThousandMalformedRequests) {
  ServerProcess s(dir_.path(), serveArgs("--workers 0 --max-body 4096"));
  ASSERT_GT(s.port(), 0) << s.output();
  // One curl run, 1000 transfers (curl's --next through a config file).
  const std::vector<std::pair<std::string, int>> bodies = {
      {"{bad", 400},
      {"", 400},
      {"[1,2,3]", 400},
      {"{\"kind\": 7}", 400},
      {"{\"kind\": \"replay\"}", 400},
      {"{\"kind\": \"paint\", \"log\": \"logs/short.jsonl\"}", 400},
      {"{\"kind\": \"replay\", \"log\": \"logs/short.jsonl\", \"options\": {\"speed\": 2}}", 400},
      {"{\"kind\": \"replay\", \"log\": \"logs/short.jsonl\", \"options\": {\"rate\": \"fast\"}}", 400},
      {"{\"kind\": \"replay\", \"log\": \"logs/short.jsonl\", \"extra\": 1}", 400},
      {"\"" + std::string(5000, 'x') + "\"", 413},
  };
  std::ostringstream config;
  for (int i = 0; i < 1000; ++i) {
    const auto& [body, _] = bodies[i % bodies.size()];
    const std::string file = dir_.write("bodies/" + std::to_string(i % bodies.size()), body);
    if (i) config << "next\n";
    config << "url = \"" << s.url("/v1/jobs") << "\"\nrequest = \"POST\"\ndata-binary = \"@" << file
           << "\"\noutput = \"/dev/null\"\nwrite-out = \"%{http_code}\\n\"\n";
  }
  const std::string config_file = dir_.write("curl.config", config.str());
  std::string out;
  test::run("curl -s -m 600 -K " + quote(config_file), out);
  std::istringstream codes(out);
  int n = 0, expected = 0;
  for (std::string line; std::getline(codes, line); ++n)
    if (!line.empty() && std::stoi(line) == bodies[n % bodies.size()].second) ++expected;
  EXPECT_EQ(n, 1000);
  EXPECT_EQ(expected, 1000) << out.substr(0, 400);
  EXPECT_EQ(curl(s.url("/v1/health")).j()["status"], "ok");
  EXPECT_EQ(curl(s.url("/v1/jobs")).j()["jobs"].size(), 0u);
  // Raw garbage on the socket, too.
  test::run("printf 'NOT HTTP\\r\\n\\r\\n\\x00\\xff' | curl -s -m 5 telnet://127.0.0.1:" + std::to_string(s.port()) +
                " > /dev/null",
            out);
  EXPECT_EQ(curl(s.url("/v1/health")).status, 200);
}

// What the front door (replay/server/front_door.h) answers itself, and what
// it refuses before CivetWeb sees a byte.
TEST_F(ServerTest, FrontDoorAnswersProbesAndRefusesWhatItCannotTake) {
  ServerProcess s(dir_.path(), serveArgs("--workers 0 --max-body 4096"));
  ASSERT_GT(s.port(), 0) << s.output();
  EXPECT_EQ(curl(s.url("/healthz")).j()["status"], "alive");
  // No workers: not ready, saying why.
  const Reply not_ready = curl(s.url("/readyz"));
  EXPECT_EQ(not_ready.status, 503);
  EXPECT_NE(not_ready.j()["why"].get<std::string>().find("--workers 0"), std::string::npos) << not_ready.body;
  EXPECT_EQ(curl(s.url("/healthz"), "-X POST").status, 405);
  // Bodies over the limit by Content-Length, chunked bodies, heads over 16 KiB.
  const std::string big = dir_.write("big.json", std::string(5000, ' '));
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-X POST --data-binary @" + quote(big)).status, 413);
  EXPECT_EQ(curl(s.url("/v1/jobs"), "-X POST -H 'Transfer-Encoding: chunked' --data-binary @" + quote(big)).status,
            411);
  EXPECT_EQ(curl(s.url("/v1/health"), "-H 'X-Long: " + std::string(17000, 'a') + "'").status, 431);
  // The OpenAPI description names every route the server answers.
  const json spec = curl(s.url("/v1/openapi.json")).j();
  EXPECT_EQ(spec["openapi"], "3.0.3");
  for (const char* path : {"/healthz", "/readyz", "/v1/openapi.json", "/v1/health", "/metrics", "/v1/robots",
                           "/v1/jobs", "/v1/jobs/{id}", "/v1/jobs/{id}/artifacts/{path}", "/v1/stream"})
    EXPECT_TRUE(spec["paths"].contains(path)) << path;
  // Kept-alive requests each get their answer (one per connection).
  std::string out;
  test::run("curl -s -m 10 -o /dev/null -o /dev/null -w '%{http_code}\\n' " + quote(s.url("/v1/health")) + " " +
                quote(s.url("/healthz")),
            out);
  EXPECT_EQ(out, "200\n200\n");
  // Request bytes that are not UTF-8, quoted back in a message, are replaced
  // (they once threw out of the JSON writer and ended the server); raw
  // non-ASCII bytes in a target are refused by the door.
  const Reply odd = curl(s.url("/v1/jobs/%c3%28x"));
  EXPECT_EQ(odd.status, 404);
  EXPECT_NO_THROW(odd.j()) << odd.body;
  test::run("printf 'GET /v1/jobs/\\303( HTTP/1.1\\r\\n\\r\\n' | curl -s -m 5 telnet://127.0.0.1:" +
                std::to_string(s.port()),
            out);
  EXPECT_EQ(out.rfind("HTTP/1.1 400", 0), 0u) << out;
  EXPECT_EQ(curl(s.url("/healthz")).status, 200);
  // With workers, ready; the counters are in /metrics.
  ServerProcess ready(dir_.path(), serveArgs("--workers 1"));
  ASSERT_GT(ready.port(), 0) << ready.output();
  EXPECT_EQ(curl(ready.url("/readyz")).status, 200);
  EXPECT_NE(curl(ready.url("/metrics")).body.find("egotwin_connections_dropped_slow_total 0"), std::string::npos);
}

// The stream: tests/support/stream_client.py's modes.
class StreamTest : public ServerTest {
 protected:
  int client(const ServerProcess& s, const std::string& mode, json& result, const std::string& token = "") {
    std::string out;
    const std::string script = (fs::path(test::assetsDir()).parent_path() / "tests/support/stream_client.py").string();
    const int rc = test::run("timeout 300 /usr/bin/python3 " + quote(script) + " ws://127.0.0.1:" +
                                 std::to_string(s.port()) + "/v1/stream " + mode + (token.empty() ? "" : " " + token),
                             out);
    const auto brace = out.rfind("\n{");
    try {
      result = json::parse(out.substr(brace == std::string::npos ? 0 : brace + 1));
    } catch (const std::exception&) {
      result = {{"output", out}};
    }
    return rc;
  }
  void SetUp() override {
    ServerTest::SetUp();
    std::string out;
    if (test::run("/usr/bin/python3 -c 'import websockets'", out) != 0)
      GTEST_SKIP() << "python3-websockets not installed";
  }
};

TEST_F(StreamTest, AnswersEverySampleInOrder) {
  ServerProcess s(dir_.path(), serveArgs());
  ASSERT_GT(s.port(), 0) << s.output();
  json r;
  ASSERT_EQ(client(s, "session", r), 0) << r.dump();
  EXPECT_EQ(r["answers"], 20);
  EXPECT_TRUE(r["in_order"].get<bool>());
  EXPECT_EQ(r["opened"]["mapping"], "manus_dg5f_egopi");
  const json& last = r["last"];
  EXPECT_EQ(last["type"], "targets");
  EXPECT_EQ(last["arm_q"]["left"].size(), 7u);
  EXPECT_EQ(last["arm_q"]["right"].size(), 7u);
  EXPECT_EQ(last["hand_q"]["right"].size(), 20u);
  EXPECT_TRUE(last["ik"]["right"]["success"].get<bool>()) << last["ik"].dump();
  EXPECT_TRUE(last["collisions"].is_array());
  for (const auto& c : last["collisions"]) EXPECT_GT(c["depth"].get<double>(), 0);
  EXPECT_EQ(last["dropped"], 0);
  EXPECT_GE(last["latency_ms"].get<double>(), 0);
  EXPECT_EQ(r["bad"]["type"], "error");
  const Reply metrics = curl(s.url("/metrics"));
  EXPECT_NE(metrics.body.find("egotwin_stream_samples_answered_total 20"), std::string::npos) << metrics.body;
}

#if EGOTWIN_HAVE_EGL
// Rendered frames on the stream, at a lower rate than the targets: the
// ego camera every 5 answers, as JPEG.
TEST_F(StreamTest, RepairsEachSampleWhenAsked) {
  ServerProcess s(dir_.path(), serveArgs());
  ASSERT_GT(s.port(), 0) << s.output();
  json r;
  ASSERT_EQ(client(s, "repair", r), 0) << r.dump();
  ASSERT_EQ(r["answers"], 20);
  int changed = 0;
  for (const auto& a : r["repairs"]) {
    ASSERT_TRUE(a["repair"].is_object()) << a.dump();
    changed += a["repair"]["changed"].get<bool>();
    EXPECT_FALSE(a["repair"]["failed"].get<bool>()) << a.dump();
    EXPECT_LE(a["deepest"].get<double>(), 0.001) << a.dump();
  }
  EXPECT_GT(changed, 0) << "fists should need repair: " << r.dump();
}

TEST_F(StreamTest, SendsRenderedFramesEveryNAnswers) {
  EGOTWIN_REQUIRE_EGL();
  ServerProcess s(dir_.path(), serveArgs());
  ASSERT_GT(s.port(), 0) << s.output();
  json r;
  ASSERT_EQ(client(s, "frames", r), 0) << r.dump();
  EXPECT_EQ(r["answers"], 20);
  EXPECT_TRUE(r["errors"].empty()) << r["errors"].dump();
  ASSERT_EQ(r["frames"].size(), 4u) << r["frames"].dump();  // after answers 1, 6, 11 and 16
  for (const auto& f : r["frames"]) {
    EXPECT_EQ(f["camera"], "ego");
    EXPECT_EQ(f["width"], 1280);
    EXPECT_EQ(f["height"], 720);
    EXPECT_EQ(f["soi"], "ffd8") << "a JPEG starts with SOI";
    EXPECT_EQ(f["eoi"], "ffd9") << "and ends with EOI";
  }
}
#endif

TEST_F(StreamTest, KeepsTheNewestSampleAndCountsTheDropped) {
  ServerProcess s(dir_.path(), serveArgs());
  ASSERT_GT(s.port(), 0) << s.output();
  json r;
  ASSERT_EQ(client(s, "burst", r), 0) << r.dump();
  EXPECT_EQ(r["answers"].get<int>() + r["dropped"].get<int>(), 200);
  EXPECT_TRUE(r["in_order"].get<bool>());
  EXPECT_NEAR(r["last_t"].get<double>(), 1.99, 1e-9);  // the newest is never the one dropped
}

TEST_F(StreamTest, WatchdogHoldsTheLastSafeTargets) {
  ServerProcess s(dir_.path(), serveArgs());
  ASSERT_GT(s.port(), 0) << s.output();
  json r;
  ASSERT_EQ(client(s, "watchdog", r), 0) << r.dump();
  EXPECT_EQ(r["watchdog"]["type"], "watchdog");
  EXPECT_TRUE(r["watchdog"]["holding"].get<bool>());
  EXPECT_GE(r["watchdog"]["silent_ms"].get<double>(), 300 - 1);
  EXPECT_TRUE(r["after"]["resumed"].get<bool>());
  // What it holds: the last answer without a collision.
  if (r["before"]["safe"].get<bool>())
    EXPECT_EQ(r["watchdog"]["targets"]["arm_q"], r["before"]["arm_q"]) << r["watchdog"].dump();
  else
    ADD_FAILURE() << "the open hand collides: " << r["before"]["collisions"].dump();
}

TEST_F(StreamTest, StreamNeedsTheTokenWhenConfigured) {
  const std::string token_file = dir_.write("token", "tok-123\n");
  ServerProcess s(dir_.path(), serveArgs("--token-file " + quote(token_file)));
  ASSERT_GT(s.port(), 0) << s.output();
  json r;
  EXPECT_NE(client(s, "session", r), 0);
  EXPECT_EQ(client(s, "session", r, "tok-123"), 0) << r.dump();
}

// The live stream with a One-Euro filter on its targets: a glove that jumps
// moves the filtered hand targets only part of the way at once, and they
// settle on the unfiltered targets once the glove holds still.
TEST(StreamSession, OneEuroFilterSmoothsTheTargets) {
  const auto rig = replay::buildStreamRig("r1pro_tesollo", "");
  replay::StreamSession plain(rig), smooth(rig);
  smooth.setFilter(retarget::OneEuroOptions{1.0, 0.0, 1.0});
  EXPECT_THROW(smooth.setFilter(retarget::OneEuroOptions{-1.0, 0.0, 1.0}), std::invalid_argument);
  smooth.setFilter(retarget::OneEuroOptions{1.0, 0.0, 1.0});
  replay::StreamSample sample;
  std::array<double, 20> open{}, fist{};
  for (int i = 4; i < 20; ++i) fist[i] = (i % 4 == 0) ? 0.0 : 60.0;  // flexions, no spreads
  const int c = rig->teleop->maps[1]->coordinate(rig->teleop->maps[1]->outputs() - 1);  // a right-hand joint
  double moved_plain = 0, moved_smooth = 0, start = 0;
  for (int k = 0; k < 400; ++k) {
    sample.t = 0.01 * k;
    sample.glove[1] = k < 100 ? open : fist;
    const double a = plain.step(sample).q[c], b = smooth.step(sample).q[c];
    if (k == 99) start = a;
    if (k == 100) {
      moved_plain = a - start;
      moved_smooth = b - start;
    }
    if (k == 399) {
      EXPECT_NEAR(b, a, 1e-3) << "settled";
    }
  }
  ASSERT_GT(std::abs(moved_plain), 0.1);
  EXPECT_LT(std::abs(moved_smooth), 0.1 * std::abs(moved_plain));
}

}  // namespace
}  // namespace egotwin
