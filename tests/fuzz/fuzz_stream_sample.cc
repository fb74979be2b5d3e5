// Stream messages (replay/server/stream_session.h): a sample parsed, then
// stepped through a session of the embedded r1pro_tesollo rig (hand map,
// filter, arm IK), as the live stream does with every message.
#include <exception>

#include <nlohmann/json.hpp>

#include "replay/server/stream_session.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto rig = egotwin::replay::buildStreamRig("r1pro_tesollo", "");
  static egotwin::replay::StreamSession session(rig);
  try {
    const nlohmann::json message = nlohmann::json::parse(egotwin::fuzz::asString(data, size));
    const egotwin::replay::StreamSample sample = egotwin::replay::parseStreamSample(message);
    (void)session.targetsJson(session.step(sample)).dump(-1, ' ', false,
                                                        nlohmann::json::error_handler_t::replace);
  } catch (const std::exception&) {
  }
  return 0;
}
