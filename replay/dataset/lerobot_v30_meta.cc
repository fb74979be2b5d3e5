#include "replay/dataset/lerobot_v30_meta.h"

#include <fstream>
#include <functional>
#include <stdexcept>

#include "replay/dataset/episode_features.h"
#include "replay/dataset/parquet_writer.h"
#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A column of the episodes table, typed by its first value as pyarrow's
// Table.from_pydict types LeRobot's episode dicts (dataset_metadata.py,
// _flush_metadata_buffer): integers int64, reals double, text string,
// nested arrays lists of lists; null only where we write one (the
// unpaired episodes' paired_episode_index).
struct TableColumn {
  std::string name;
  json first;  // the first row's value, which types the column
};

// A nested array's dimensions (each inner array as long as the first of
// its level) and whether its values are all integers.
std::vector<int> dimsOf(const json& v, bool& integers) {
  std::vector<int> dims;
  for (const json* at = &v; at->is_array(); at = &at->front()) {
    dims.push_back(static_cast<int>(at->size()));
    if (at->empty()) break;
  }
  integers = true;
  std::function<void(const json&)> scan = [&](const json& x) {
    if (x.is_array())
      for (const auto& y : x) scan(y);
    else if (!x.is_number_integer() && !x.is_number_unsigned())
      integers = false;
  };
  scan(v);
  return dims;
}

// A nested array's values, flattened row-major.
template <typename T>
void flatten(const json& v, std::vector<T>& out) {
  if (v.is_array())
    for (const auto& x : v) flatten(x, out);
  else
    out.push_back(v.get<T>());
}

void addColumn(ParquetSchema& schema, const std::string& name, const json& first) {
  if (first.is_string()) {
    schema.addColumn(name, ParquetType::kString);
  } else if (first.is_boolean()) {
    schema.addColumn(name, ParquetType::kBool);
  } else if (first.is_number_integer() || first.is_number_unsigned() || first.is_null()) {
    schema.addColumn(name, ParquetType::kInt64);
  } else if (first.is_number()) {
    schema.addColumn(name, ParquetType::kFloat64);
  } else if (first.is_array()) {
    bool integers = true;
    std::vector<int> dims = dimsOf(first, integers);
    if (dims.size() == 1) dims.clear();  // a flat list: any length
    if (!first.empty() && first.front().is_string())
      schema.addList(name, ParquetType::kString);
    else
      schema.addList(name, integers ? ParquetType::kInt64 : ParquetType::kFloat64, dims);
  } else {
    throw std::invalid_argument("episodes table: column '" + name + "' holds " + first.type_name());
  }
}

ParquetValue cellOf(const ParquetColumn& column, const json& v) {
  if (v.is_null()) return std::int64_t{-1};  // no paired episode: -1, the table has no nulls
  switch (column.type) {
    case ParquetType::kString: return v.get<std::string>();
    case ParquetType::kBool: return v.get<bool>();
    case ParquetType::kInt64: return v.get<std::int64_t>();
    case ParquetType::kFloat64: return v.get<double>();
    case ParquetType::kStringList: return v.get<std::vector<std::string>>();
    case ParquetType::kInt64List: {
      std::vector<std::int64_t> flat;
      flatten(v, flat);
      return flat;
    }
    case ParquetType::kFloat64List: {
      std::vector<double> flat;
      flatten(v, flat);
      return flat;
    }
    default: break;
  }
  throw std::invalid_argument("episodes table: column '" + column.name + "' of an unexpected type");
}

// One row per episode, columns in LeRobot's order: the episode's own
// fields, its data and video pointers, its statistics, the table's own
// place; then the export's fields.
std::vector<std::pair<std::string, json>> episodeRow(const LeRobotV30Meta& meta, const EpisodeLayout& ep) {
  std::vector<std::pair<std::string, json>> row;
  row.emplace_back("episode_index", ep.record.at("episode_index"));
  row.emplace_back("tasks", ep.record.at("tasks"));
  row.emplace_back("length", ep.record.at("length"));
  row.emplace_back("data/chunk_index", ep.data.chunk);
  row.emplace_back("data/file_index", ep.data.file);
  row.emplace_back("dataset_from_index", ep.from_index);
  row.emplace_back("dataset_to_index", ep.to_index);
  for (std::size_t c = 0; c < meta.cameras.size(); ++c) {
    const std::string key = "videos/" + videoFeatureKey(meta.cameras[c]) + "/";
    row.emplace_back(key + "chunk_index", ep.videos[c].chunk);
    row.emplace_back(key + "file_index", ep.videos[c].file);
    row.emplace_back(key + "from_timestamp", ep.from_timestamp[c]);
    row.emplace_back(key + "to_timestamp", ep.to_timestamp[c]);
  }
  for (const auto& [feature, stats] : ep.stats.items())
    for (const auto& [stat, value] : stats.items()) row.emplace_back("stats/" + feature + "/" + stat, value);
  row.emplace_back("meta/episodes/chunk_index", 0);
  row.emplace_back("meta/episodes/file_index", 0);
  for (const auto& [key, value] : ep.record.items())
    if (key != "episode_index" && key != "tasks" && key != "length") row.emplace_back(key, value);
  return row;
}

void writeEpisodesTable(const fs::path& root, const LeRobotV30Meta& meta) {
  const fs::path path = root / "meta" / "episodes" / "chunk-000" / "file-000.parquet";
  if (meta.episodes.empty()) return;
  std::vector<std::vector<std::pair<std::string, json>>> rows;
  for (const auto& ep : meta.episodes) rows.push_back(episodeRow(meta, ep));
  ParquetSchema schema;
  for (const auto& [name, value] : rows.front()) addColumn(schema, name, value);
  ParquetWriter out(path.string(), schema);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != schema.size())
      throw std::runtime_error(path.string() + ": episode " + std::to_string(r) + " has other columns than episode 0");
    std::vector<ParquetValue> cells;
    for (std::size_t c = 0; c < schema.size(); ++c) cells.push_back(cellOf(schema.columns()[c], rows[r][c].second));
    out.appendRow(cells);
  }
  out.close();
}

// meta/tasks.parquet as pandas writes LeRobot's task table (io_utils.py,
// write_tasks: a DataFrame of task_index indexed by the task text): the
// index is stored as a last column, and the "pandas" metadata names it
// the index so pandas.read_parquet gives the table back indexed by task.
void writeTasks(const fs::path& root, const std::vector<std::string>& tasks) {
  ParquetSchema schema;
  schema.addColumn("task_index", ParquetType::kInt64).addColumn("task", ParquetType::kString);
  const json pandas = {
      {"index_columns", {"task"}},
      {"column_indexes", {{{"name", nullptr}, {"field_name", nullptr}, {"pandas_type", "unicode"},
                           {"numpy_type", "object"}, {"metadata", {{"encoding", "UTF-8"}}}}}},
      {"columns",
       {{{"name", "task_index"}, {"field_name", "task_index"}, {"pandas_type", "int64"}, {"numpy_type", "int64"},
         {"metadata", nullptr}},
        {{"name", "task"}, {"field_name", "task"}, {"pandas_type", "unicode"}, {"numpy_type", "object"},
         {"metadata", nullptr}}}},
      {"creator", {{"library", "egotwin"}, {"version", "0.1.0"}}},
      {"pandas_version", "2.2.3"}};
  ParquetWriteOptions options;
  options.metadata = {{"pandas", pandas.dump()}};
  ParquetWriter out((root / "meta" / "tasks.parquet").string(), schema, options);
  for (std::size_t i = 0; i < tasks.size(); ++i) out.appendRow({std::int64_t(i), tasks[i]});
  out.close();
}

}  // namespace

json readMetaJson(const fs::path& path, const std::string& hint) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read" + (hint.empty() ? "" : " (" + hint + ")"));
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path.string() + ": not JSON (" + e.what() + ")");
  }
}

json layoutToJson(const EpisodeLayout& ep) {
  json videos = json::array();
  for (const auto& v : ep.videos) videos.push_back({v.chunk, v.file});
  return {{"record", ep.record},
          {"stats", ep.stats},
          {"data", {ep.data.chunk, ep.data.file}},
          {"dataset_from_index", ep.from_index},
          {"dataset_to_index", ep.to_index},
          {"videos", videos},
          {"from_timestamp", ep.from_timestamp},
          {"to_timestamp", ep.to_timestamp}};
}

EpisodeLayout layoutFromJson(const json& j, std::size_t cameras) {
  EpisodeLayout ep;
  std::string field;
  try {
    auto at = [&](const char* name) -> const json& {
      field = name;
      return j.at(name);
    };
    ep.record = at("record");
    ep.stats = at("stats");
    const auto data = at("data").get<std::vector<std::size_t>>();
    ep.from_index = at("dataset_from_index").get<std::size_t>();
    ep.to_index = at("dataset_to_index").get<std::size_t>();
    const auto videos = at("videos").get<std::vector<std::vector<std::size_t>>>();
    ep.from_timestamp = at("from_timestamp").get<std::vector<double>>();
    ep.to_timestamp = at("to_timestamp").get<std::vector<double>>();
    field = "data";
    if (data.size() != 2) throw std::runtime_error("[chunk, file] expected");
    ep.data = {data[0], data[1]};
    field = "videos";
    if (videos.size() != cameras || ep.from_timestamp.size() != cameras || ep.to_timestamp.size() != cameras)
      throw std::runtime_error("one entry per camera expected");
    for (const auto& v : videos) {
      if (v.size() != 2) throw std::runtime_error("[chunk, file] expected");
      ep.videos.push_back({v[0], v[1]});
    }
  } catch (const std::exception& e) {
    throw std::runtime_error("field '" + field + "': " + e.what());
  }
  return ep;
}

json leRobotV30Info(const LeRobotV30Meta& meta) {
  std::size_t frames = 0;
  for (const auto& ep : meta.episodes) frames += ep.to_index - ep.from_index;
  const std::size_t n = meta.episodes.size();
  // The fields and their order of DatasetInfo (utils.py), v3.0.
  json info;
  info["codebase_version"] = "v3.0";
  info["fps"] = meta.info.fps;
  info["features"] = meta.info.features;
  info["total_episodes"] = n;
  info["total_frames"] = frames;
  info["total_tasks"] = meta.tasks.size();
  info["chunks_size"] = meta.limits.chunk_size;
  info["data_files_size_in_mb"] = meta.limits.data_file_mb;
  info["video_files_size_in_mb"] = meta.limits.video_file_mb;
  info["data_path"] = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet";
  info["video_path"] = meta.cameras.empty()
                           ? json(nullptr)
                           : json("videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4");
  info["robot_type"] = meta.info.robot_type;
  info["splits"] = {{"train", "0:" + std::to_string(n)}};
  return info;
}

void writeLeRobotV30Meta(const fs::path& root, const LeRobotV30Meta& meta) {
  std::string lines;
  for (const auto& ep : meta.episodes) lines += layoutToJson(ep).dump() + "\n";
  twin::writeFileAtomically((root / "meta" / "egotwin_episodes.jsonl").string(), lines);
  writeTasks(root, meta.tasks);
  writeEpisodesTable(root, meta);
  twin::writeFileAtomically((root / "meta" / "stats.json").string(), meta.stats.dump(4) + "\n");
  twin::writeFileAtomically((root / "meta" / "info.json").string(), leRobotV30Info(meta).dump(4) + "\n");
}

}  // namespace egotwin::replay
