#include "replay/log/log_input.h"

#include <filesystem>
#include <fstream>

namespace egotwin::replay {

std::optional<ImportFormat> logFormatOf(const std::string& path, const std::string& from) {
  if (from == "native") return std::nullopt;
  if (!from.empty()) return parseImportFormat(from);
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".mcap" || ext == ".db3" || std::filesystem::is_directory(path))
    return ImportFormat::kRosbag2;
  if (ext == ".h5" || ext == ".hdf5") return ImportFormat::kEgoDex;
  if (ext == ".npy" || ext == ".npz") return ImportFormat::kNpy;
  if (ext != ".csv") return std::nullopt;
  std::ifstream in(path);
  std::string first;
  while (std::getline(in, first))
    if (!first.empty() && first[0] != '#') break;
  if (first.rfind("Frame,Elapsed_Time_In_Milliseconds", 0) == 0) return ImportFormat::kManusCsv;
  if (first.rfind("tracking_timestamp_us,", 0) == 0 && first.find("_landmark_0_device") != std::string::npos)
    return ImportFormat::kAriaMps;
  for (const char* key : {"t,", "time,", "timestamp,"})
    if (first.rfind(key, 0) == 0 && first.find("headset_qw") != std::string::npos) return ImportFormat::kPoseCsv;
  for (const char* key : {"frame,", "t,"}) {
    const std::string k(key);
    if (first.rfind(k + "j0_x", 0) == 0 || first.rfind(k + "left_j0_x", 0) == 0 ||
        first.rfind(k + "right_j0_x", 0) == 0)
      return ImportFormat::kKeypointsCsv;
  }
  return std::nullopt;
}

TeleopLog openLog(const std::string& path, const std::string& from, const ImportOptions& options,
                  LogReadReport* report) {
  if (!std::filesystem::exists(path)) throw LogError(path, 0, "no such file");
  const auto format = logFormatOf(path, from);
  return format ? importLog(path, *format, options, report) : readLog(path, report);
}

}  // namespace egotwin::replay
