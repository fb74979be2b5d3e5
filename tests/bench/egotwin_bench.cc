// egotwin-bench NAME [--json]: every benchmark of the project, one program.
// With --json it prints one object {"bench": NAME, "machine": {...}, ...}.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <thread>

#include "tests/bench/bench_support.h"
#include "tests/support/test_support.h"
#include "twin/bullet_world.h"
#include "twin/kinematics.h"

using nlohmann::json;
using egotwin::bench::medianUs;

namespace {

json machine() {
  std::string cpu;
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return {{"cpu", cpu},
          {"cores", std::thread::hardware_concurrency()},
          {"compiler", std::string("g++ ") + __VERSION__},
          {"bullet", "double precision"}};
}

// On one model source (embedded or vendor):
// load_ms.<preset>: config + URDFs + meshes read and compiled, median of 5.
// world_ms.<preset>: the Bullet world built from the model (hulls included).
// fk_us: FK of every link and frame of r1pro_tesollo; step_us: one 1 kHz
// Bullet step of r1pro_tesollo under PD with gravity, its right arm moving.
json twinFigures(egotwin::twin::ModelSource source) {
  using egotwin::test::loadPreset;
  json out;
  for (const std::string preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    out["load_ms"][preset] = medianUs(5, [&] { loadPreset(preset, source); }) / 1000;
    const auto model = loadPreset(preset, source);
    out["world_ms"][preset] = medianUs(3, [&] { egotwin::twin::World w(model); }) / 1000;
  }
  const auto model = loadPreset("r1pro_tesollo", source);
  egotwin::twin::KinematicsData data(*model);
  Eigen::VectorXd q = model->neutralConfiguration();
  out["fk_us"] = medianUs(20000, [&] {
    q[0] += 1e-9;  // keep the work from being hoisted
    egotwin::twin::forwardKinematics(*model, q, data);
  });
  egotwin::twin::World world(model);
  Eigen::VectorXd target = model->neutralConfiguration();
  for (int c : model->groups.at("right_arm")) target[c] += 0.3;
  world.setTargets(target);
  for (int i = 0; i < 200; ++i) world.step();  // warm up
  out["step_us"] = medianUs(2000, [&] { world.step(); });
  out["links"] = model->link_name.size();
  out["dof"] = model->nq;
  return out;
}

// The embedded models' figures at the top level, the vendor models' under
// `vendor.` (absent, with a note on stderr, where the vendor files are).
}  // namespace

namespace egotwin::bench {

json benchTwin() {
  json out = twinFigures(egotwin::twin::ModelSource::kEmbedded);
  if (egotwin::test::vendorModels().empty())
    std::cerr << "egotwin-bench: vendor models not found (EGOTWIN_VENDOR_MODELS): no vendor figures\n";
  else
    out["vendor"] = twinFigures(egotwin::twin::ModelSource::kVendor);
  return out;
}

// The peers (PyBullet, MuJoCo, Pinocchio, coal, CoACD, dex-retargeting)
// beside our figures, measured in one run by tests/bench/peers/run_peers.py
// in the peers' own venv (made first by make_venv.sh from its pinned
// requirements.txt, kept while they are unchanged). Our figures there come
// from this program's other benchmarks, run by the script in the same run.
std::string peersPython() {
  const char* env = std::getenv("EGOTWIN_PEERS_PYTHON");
  return env && *env ? env : EGOTWIN_PEERS_PYTHON_DEFAULT;
}

ScriptJson runJsonScript(const std::string& command) {
  ScriptJson r;
  r.status = egotwin::test::run("( " + command + " 2>&3 ) 3>&2", r.output);
  const std::size_t start = r.output.find('{');
  try {
    if (start != std::string::npos) {
      r.out = json::parse(r.output.substr(start));
      r.parsed = true;
    }
  } catch (const std::exception&) {
  }
  return r;
}

json benchPeers() {
  const std::string peers = std::string(EGOTWIN_BENCH_SOURCE_DIR) + "/peers";
  const std::string python = peersPython();
  const std::string venv = std::filesystem::path(python).parent_path().parent_path().string();
  std::string output;
  if (egotwin::test::run("bash " + egotwin::test::shellQuote(peers + "/make_venv.sh") + " " +
                             egotwin::test::shellQuote(venv) + " >&2",
                         output) != 0)
    return {{"error", "could not make the peers' venv at " + venv}};
  char self[4096] = {};
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  const std::string bench = n > 0 ? std::string(self, n) : "egotwin-bench";
  std::string command = egotwin::test::shellQuote(python) + " " + egotwin::test::shellQuote(peers + "/run_peers.py") +
                        " --json --egotwin " + egotwin::test::shellQuote(egotwin::test::egotwinBinary()) +
                        " --bench " + egotwin::test::shellQuote(bench) + " --assets " +
                        egotwin::test::shellQuote(egotwin::test::assetsDir());
  if (!egotwin::test::vendorModels().empty())
    command += " --vendor " + egotwin::test::shellQuote(egotwin::test::vendorModels());
  if (std::getenv("EGOTWIN_BENCH_QUICK")) command += " --quick";
  ScriptJson r = runJsonScript(command);
  if (!r.parsed) return {{"error", "run_peers.py failed (" + std::to_string(r.status) + "): " + r.output.substr(0, 4000)}};
  r.out.erase("bench");
  r.out.erase("machine");
  if (r.status != 0) r.out["exit_status"] = r.status;
  return r.out;
}

// Exports sharded over a local Ray (tests/bench/scale_bench.py), in the
// package's venv, where the launcher egotwin.ray and ray are.
json benchScale() {
  const char* env = std::getenv("EGOTWIN_PACKAGE_PYTHON");
  const std::string python = env && *env ? env : EGOTWIN_PACKAGE_PYTHON_DEFAULT;
  std::string command = egotwin::test::shellQuote(python) + " " +
                        egotwin::test::shellQuote(std::string(EGOTWIN_BENCH_SOURCE_DIR) + "/scale_bench.py") + " " +
                        egotwin::test::shellQuote(egotwin::test::egotwinBinary()) + " " +
                        egotwin::test::shellQuote(egotwin::test::assetsDir() + "/logs");
  if (std::getenv("EGOTWIN_BENCH_QUICK")) command += " --quick";
  ScriptJson r = runJsonScript(command);
  if (!r.parsed || r.status != 0)
    return {{"error", "scale_bench.py failed (" + std::to_string(r.status) + ", python " + python +
                          "; run scripts/python-envs.sh BUILD_DIR): " + r.output.substr(0, 4000)}};
  return r.out;
}

}  // namespace egotwin::bench

int main(int argc, char** argv) {
  const std::map<std::string, std::function<json()>> benches = {
      {"twin", egotwin::bench::benchTwin},
      {"ik", egotwin::bench::benchIk},
      {"retarget", egotwin::bench::benchRetarget},
      {"replay", egotwin::bench::benchReplay},
      {"audit", egotwin::bench::benchAudit},
      {"stream", egotwin::bench::benchStream},
      {"peers", egotwin::bench::benchPeers},
      {"scale", egotwin::bench::benchScale},
#if EGOTWIN_HAVE_EGL
      {"render", egotwin::bench::benchRender},
      {"export", egotwin::bench::benchExport},
#endif
  };
  CLI::App app{"egotwin-bench: the project's benchmarks"};
  std::string name;
  bool as_json = false;
  std::string names;
  for (const auto& [n, f] : benches) names += (names.empty() ? "" : ", ") + n;
  app.add_option("name", name, "benchmark: " + names)->required();
  app.add_flag("--json", as_json, "print one JSON object");
  CLI11_PARSE(app, argc, argv);
  const auto it = benches.find(name);
  if (it == benches.end()) {
    std::cerr << "egotwin-bench: unknown benchmark '" << name << "'; choose one of " << names << "\n";
    return 2;
  }
  json result = it->second();
  result["bench"] = name;
  result["machine"] = machine();
  std::cout << (as_json ? result.dump() : result.dump(2)) << "\n";
  return 0;
}
