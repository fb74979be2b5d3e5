#include "tests/support/test_support.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <sys/wait.h>

#include "twin/robot_config.h"
#include "twin/urdf_loader.h"

namespace fs = std::filesystem;

namespace egotwin::test {

std::string vendorModels() {
  const char* env = std::getenv("EGOTWIN_VENDOR_MODELS");
  const std::string dir = env && *env ? env : EGOTWIN_DEFAULT_VENDOR_MODELS;
  return fs::is_directory(fs::path(dir) / "galaxea_r1pro") ? dir : "";
}

std::string vendorFile(const std::string& relative) {
  const std::string root = vendorModels();
  if (root.empty()) return "";
  const fs::path p = fs::path(root) / relative;
  return fs::exists(p) ? p.string() : "";
}

std::string assetsDir() { return EGOTWIN_SOURCE_ASSETS; }
std::string egotwinBinary() { return EGOTWIN_BINARY; }

std::shared_ptr<const twin::RobotModel> vendorUrdf(const std::string& relative) {
  static std::map<std::string, std::shared_ptr<const twin::RobotModel>> cache;
  auto& slot = cache[relative];
  if (!slot) {
    const std::string path = vendorFile(relative);
    if (path.empty()) throw std::runtime_error("vendor file missing: " + relative);
    slot = twin::compile(twin::loadUrdf(path, {}));
  }
  return slot;
}

std::shared_ptr<const twin::RobotModel> preset(const std::string& name, twin::ModelSource source) {
  static std::map<std::pair<std::string, twin::ModelSource>, std::shared_ptr<const twin::RobotModel>> cache;
  auto& slot = cache[{name, source}];
  if (!slot) slot = loadPreset(name, source);
  return slot;
}

std::shared_ptr<const twin::RobotModel> loadPreset(const std::string& name, twin::ModelSource source) {
  twin::RobotConfigOptions options;
  options.model_source = source;
  options.urdf.model_path = twin::ModelPath({vendorModels()});
  options.presets_dir = assetsDir() + "/robots";
  return twin::compile(
      twin::loadRobotConfig(twin::resolveRobotConfig(name, options.presets_dir), options));
}

Eigen::VectorXd randomConfiguration(const twin::RobotModel& m, std::mt19937& rng, double margin) {
  Eigen::VectorXd q(m.nq);
  for (int c = 0; c < m.nq; ++c) {
    const double lo = std::isfinite(m.q_lower[c]) ? m.q_lower[c] : -M_PI;
    const double hi = std::isfinite(m.q_upper[c]) ? m.q_upper[c] : M_PI;
    const double pad = margin * (hi - lo);
    q[c] = std::uniform_real_distribution<double>(lo + pad, hi - pad)(rng);
  }
  m.applyMimic(q);
  return q;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int run(const std::string& command, std::string& output) {
  output.clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace egotwin::test
