// Job submissions as the server checks them (replay/server/jobs.h): a JSON
// body, parsed and submitted to a runner without workers, over a data root
// holding one short log (so that some inputs name a real one).
#include <exception>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "replay/server/jobs.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

egotwin::replay::JobRunner& runner() {
  static egotwin::replay::JobRunner* r = [] {
    namespace fs = std::filesystem;
    const fs::path root = egotwin::fuzz::scratchDir();
    fs::create_directories(root / "data/logs");
    fs::copy_file(EGOTWIN_FUZZ_ASSETS "/logs/synthetic_boxing.jsonl", root / "data/logs/short.jsonl",
                  fs::copy_options::overwrite_existing);
    egotwin::replay::JobRunnerOptions o;
    o.state_dir = (root / "state").string();
    o.data_root = (root / "data").string();
    o.workers = 0;
    return new egotwin::replay::JobRunner(o);
  }();
  return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const nlohmann::json request = nlohmann::json::parse(egotwin::fuzz::asString(data, size));
    const nlohmann::json job = runner().submit(request);
    runner().cancel(job["id"].get<std::string>());
  } catch (const std::exception&) {
  }
  return 0;
}
