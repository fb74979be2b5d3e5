// egotwin-bench replay: the replay's realtime factor (log seconds per wall
// second) on one core, physics at 1 kHz, over the bundled hand-exercise
// and tomato-sorting logs (the first 4 s of each), for the default solver
// settings, the other ones the replay offers and the motor-row PD it
// replaced, each with its tracking error (achieved - target q per group);
// on the boxing and packaging logs the hand-contact models alone.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include <unistd.h>

#include "replay/log/log_io.h"
#include "replay/pipeline/replay_engine.h"
#include "replay/report/replay_mcap.h"
#include "retarget/hand_map.h"
#include "tests/bench/bench_support.h"
#include "tests/support/test_support.h"

namespace egotwin::bench {

nlohmann::json benchReplay() {
  nlohmann::json out;
  const auto model = test::preset("r1pro_tesollo");
  const std::string assets = test::assetsDir();
  const auto config = retarget::loadHandMap(assets + "/maps/manus_dg5f_egopi.yaml");
  const auto calibration = retarget::loadWristCalibration(assets + "/calibration/quest_r1pro.yaml");
  std::array<std::shared_ptr<const retarget::HandMap>, 2> maps = {
      std::make_shared<retarget::HandMap>(config, model, twin::HandSide::kLeft),
      std::make_shared<retarget::HandMap>(config, model, twin::HandSide::kRight)};
  // The default, the solver's other settings, and the formulation before
  // computed-torque PD (a motor row per joint).
  struct Variant {
    const char* name;
    int iterations;
    bool limit_rows, self_contact, motor_rows, bullet_contact = false;
  } variants[] = {{"default", 100, true, true, false},
                  {"bullet_self_contact", 100, true, true, false, true},
                  {"iterations_30", 30, true, true, false},
                  {"iterations_10", 10, true, true, false},
                  {"no_limit_rows", 100, false, true, false},
                  {"no_self_contact", 100, true, false, false},
                  {"motor_rows", 100, true, true, true},
                  {"motor_rows_iterations_30_no_limit_rows", 30, false, true, true}};
  // Tracking error (achieved - target) per group, rms and max over frames.
  const std::vector<std::string> groups = {"left_arm", "right_arm", "left_hand", "right_hand"};
  // Every variant on the first two logs; the contact models alone on the others.
  const std::vector<std::string> contact_only = {"default", "bullet_self_contact", "no_self_contact"};
  for (const char* log_name : {"synthetic_hand_exercise.jsonl", "synthetic_tomato_sorting.jsonl",
                               "synthetic_boxing.jsonl", "synthetic_packaging.jsonl"}) {
    const bool all_variants = std::string(log_name).find("boxing") == std::string::npos &&
                              std::string(log_name).find("packaging") == std::string::npos;
    replay::TeleopLog log = replay::readLog(assets + "/logs/" + log_name);
    replay::TimelineOptions to;
    // The first 4 s: enough frames for a steady figure, short enough for CI-sized runs.
    replay::keepFirstSeconds(log, 4.0);
    const replay::Timeline timeline(log, to);
    const std::string key = std::filesystem::path(log_name).stem().string();
    for (const Variant& v : variants) {
      if (!all_variants && std::find(contact_only.begin(), contact_only.end(), v.name) == contact_only.end()) continue;
      replay::ReplayOptions o;
      o.solver_iterations = v.iterations;
      o.limit_rows = v.limit_rows;
      o.hand_self_contact = v.self_contact;
      o.motor_rows = v.motor_rows;
      o.bullet_hand_contact = v.bullet_contact;
      replay::Replay r(model, maps, calibration, o);
      std::size_t frames = 0;
      std::vector<double> sq(groups.size(), 0), max(groups.size(), 0);
      std::vector<Eigen::VectorXd> achieved, targets;
      const auto start = Clock::now();
      r.run(timeline, [&](const replay::ReplayFrame& f) {
        ++frames;
        achieved.push_back(f.q_achieved);
        targets.push_back(f.q_target);
      });
      const double wall = elapsedUs(start) * 1e-6;
      const double logged = frames / timeline.rate();
      nlohmann::json tracking;
      for (std::size_t g = 0; g < groups.size(); ++g) {
        const auto& coords = model->groups.at(groups[g]);
        for (std::size_t i = 0; i < achieved.size(); ++i)
          for (int c : coords) {
            const double e = std::abs(achieved[i][c] - targets[i][c]);
            sq[g] += e * e;
            max[g] = std::max(max[g], e);
          }
        const double n = std::max<double>(1, double(coords.size() * achieved.size()));
        tracking[groups[g]] = {{"rms_rad", std::sqrt(sq[g] / n)}, {"max_rad", max[g]}};
      }
      out[key][v.name] = {
          {"realtime_factor", logged / wall}, {"log_s", logged}, {"wall_s", wall}, {"tracking_error", tracking}};
    }
  }
  out["realtime_factor"] = out["synthetic_tomato_sorting"]["default"]["realtime_factor"];
  double slowest = INFINITY;
  for (const auto& [log, figures] : out.items())
    if (figures.is_object() && figures.contains("default"))
      slowest = std::min(slowest, figures["default"]["realtime_factor"].get<double>());
  out["slowest_log_realtime_factor"] = slowest;
  out["physics_hz"] = 1000;

  // Writing MCAP (replay/report/replay_mcap.h) beside the default replay
  // with physics: the tomato log's first 4 s, best of 3 each, alternating.
  {
    replay::TeleopLog log = replay::readLog(assets + "/logs/synthetic_tomato_sorting.jsonl");
    replay::keepFirstSeconds(log, 4.0);
    const replay::Timeline timeline(log, replay::TimelineOptions{});
    const auto dir = std::filesystem::temp_directory_path() / ("egotwin-bench-mcap-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    double without = INFINITY, with = INFINITY;
    std::uintmax_t bytes = 0;
    for (int run = 0; run < 3; ++run)
      for (bool mcap : {false, true}) {
        replay::Replay r(model, maps, calibration, replay::ReplayOptions{});
        std::optional<replay::ReplayMcap> file;
        const auto start = Clock::now();
        if (mcap) file.emplace((dir / "run.mcap").string(), model);
        r.run(timeline, [&](const replay::ReplayFrame& f) {
          if (file) file->add(f);
        });
        if (file) file->close();
        const double wall = elapsedUs(start) * 1e-6;
        (mcap ? with : without) = std::min(mcap ? with : without, wall);
        if (mcap) bytes = std::filesystem::file_size(dir / "run.mcap");
      }
    std::filesystem::remove_all(dir);
    out["mcap"] = {{"log", "synthetic_tomato_sorting (first 4 s)"},
                   {"wall_s_without", without},
                   {"wall_s_with", with},
                   {"share_of_replay", (with - without) / without},
                   {"bytes", bytes}};
  }
  return out;
}

}  // namespace egotwin::bench
