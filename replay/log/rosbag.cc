#include "replay/log/rosbag.h"

#include <sqlite3.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "replay/log/mcap_reader.h"
#include "twin/errors.h"
#include "twin/yaml_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool isMcap(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[5] = {};
  in.read(magic, 5);
  return in.gcount() == 5 && std::memcmp(magic, "\x89MCAP", 5) == 0;
}

bool isSqlite(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[16] = {};
  in.read(magic, 16);
  return in.gcount() == 16 && std::memcmp(magic, "SQLite format 3\0", 16) == 0;
}

// Streams a zstd file (rosbag2's `file` compression writes frames without a
// content size) into `to`.
void inflateFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw std::runtime_error(from + ": cannot open");
  std::ofstream out(to, std::ios::binary);
  if (!out) throw std::runtime_error(to + ": cannot create");
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> ctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  std::vector<char> ibuf(ZSTD_DStreamInSize()), obuf(ZSTD_DStreamOutSize());
  std::size_t last = 0;
  while (in) {
    in.read(ibuf.data(), static_cast<std::streamsize>(ibuf.size()));
    ZSTD_inBuffer input{ibuf.data(), static_cast<std::size_t>(in.gcount()), 0};
    while (input.pos < input.size) {
      ZSTD_outBuffer output{obuf.data(), obuf.size(), 0};
      last = ZSTD_decompressStream(ctx.get(), &output, &input);
      if (ZSTD_isError(last)) throw std::runtime_error(from + ": zstd: " + ZSTD_getErrorName(last));
      out.write(obuf.data(), static_cast<std::streamsize>(output.pos));
    }
  }
  if (last != 0) throw std::runtime_error(from + ": zstd: the file ends inside a frame");
  if (!out.flush()) throw std::runtime_error(to + ": cannot write");
}

struct Sqlite {
  sqlite3* db = nullptr;
  std::string file;
  explicit Sqlite(const std::string& path) : file(path) {
    if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw std::runtime_error(path + ": cannot open as SQLite: " + why);
    }
  }
  ~Sqlite() { sqlite3_close(db); }
  bool hasTable(const char* name) const {
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db, "SELECT 1 FROM sqlite_master WHERE type='table' AND name=?", -1, &st, nullptr);
    sqlite3_bind_text(st, 1, name, -1, SQLITE_STATIC);
    const bool found = sqlite3_step(st) == SQLITE_ROW;
    sqlite3_finalize(st);
    return found;
  }
  // Runs `sql`, calling `row` per result row.
  template <typename Row>
  void each(const char* sql, Row&& row) const {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) != SQLITE_OK)
      throw std::runtime_error(file + ": not a rosbag2 sqlite3 file (" + sqlite3_errmsg(db) + ")");
    std::unique_ptr<sqlite3_stmt, decltype(&sqlite3_finalize)> hold(st, &sqlite3_finalize);
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) row(st);
    if (rc != SQLITE_DONE) throw std::runtime_error(file + ": " + sqlite3_errmsg(db));
  }
};

std::string columnText(sqlite3_stmt* st, int i) {
  const auto* p = sqlite3_column_text(st, i);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(st, i)))
           : std::string();
}

// Each message of one file, in file order, with its topic's index in
// `topics`. Topics are matched across files by name (each file numbers its
// own) and added to `topics` as they are first seen.
using RawVisit = std::function<void(int topic, std::int64_t time_ns, std::string_view data)>;
void readBagFile(const std::string& storage, const std::string& file, std::vector<BagTopic>& topics,
                 bool want_data, const RawVisit& visit) {
  auto topicIndex = [&topics](const std::string& name, const std::string& type) {
    for (std::size_t i = 0; i < topics.size(); ++i)
      if (topics[i].name == name) return static_cast<int>(i);
    BagTopic t;
    t.name = name;
    t.type = type;
    topics.push_back(t);
    return static_cast<int>(topics.size() - 1);
  };
  if (storage == "mcap") {
    std::map<std::uint16_t, McapSchema> schemas;
    std::map<std::uint16_t, int> channels;
    McapVisitor v;
    v.schema = [&](const McapSchema& s) { schemas[s.id] = s; };
    v.channel = [&](const McapChannel& c) {
      const auto s = schemas.find(c.schema);
      const std::string type = s == schemas.end() ? "" : s->second.name;
      const int i = topicIndex(c.topic, type);
      BagTopic& t = topics[static_cast<std::size_t>(i)];
      t.serialization = c.message_encoding;
      if (s != schemas.end() && t.definition.empty()) {
        t.definition = s->second.data;
        t.definition_encoding = s->second.encoding;
      }
      channels[c.id] = i;
    };
    v.message = [&](std::uint16_t channel, std::uint64_t t, std::string_view data) {
      const auto c = channels.find(channel);
      if (c == channels.end())
        throw std::runtime_error(file + ": a message on channel " + std::to_string(channel) +
                                 " before that channel's record");
      visit(c->second, static_cast<std::int64_t>(t), want_data ? data : std::string_view());
    };
    readMcap(file, v);
    return;
  }
  const Sqlite db(file);
  std::map<std::int64_t, int> ids;
  db.each("SELECT id, name, type, serialization_format FROM topics", [&](sqlite3_stmt* st) {
    const int i = topicIndex(columnText(st, 1), columnText(st, 2));
    topics[static_cast<std::size_t>(i)].serialization = columnText(st, 3);
    ids[sqlite3_column_int64(st, 0)] = i;
  });
  if (db.hasTable("message_definitions"))
    db.each("SELECT topic_type, encoding, encoded_message_definition FROM message_definitions",
            [&](sqlite3_stmt* st) {
              const std::string type = columnText(st, 0);
              for (BagTopic& t : topics)
                if (t.type == type && t.definition.empty()) {
                  t.definition_encoding = columnText(st, 1);
                  t.definition = columnText(st, 2);
                }
            });
  const char* sql = want_data ? "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id"
                              : "SELECT topic_id, timestamp FROM messages";
  db.each(sql, [&](sqlite3_stmt* st) {
    const auto id = ids.find(sqlite3_column_int64(st, 0));
    if (id == ids.end())
      throw std::runtime_error(file + ": a message of topic id " + std::to_string(sqlite3_column_int64(st, 0)) +
                               ", which the topics table does not list");
    std::string_view data;
    if (want_data) {
      const void* blob = sqlite3_column_blob(st, 2);
      data = std::string_view(static_cast<const char*>(blob), static_cast<std::size_t>(sqlite3_column_bytes(st, 2)));
    }
    visit(id->second, sqlite3_column_int64(st, 1), data);
  });
}


}  // namespace

RosBag::RosBag(const std::string& path) : path_(path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const std::string meta = (fs::path(path) / "metadata.yaml").string();
    if (!fs::exists(meta)) {
      for (const auto& e : fs::directory_iterator(path))
        if (e.path().extension() == ".mcap" || e.path().extension() == ".db3") files_.push_back(e.path().string());
      std::sort(files_.begin(), files_.end());
      if (files_.empty())
        throw std::runtime_error(path + ": a bag folder holds metadata.yaml and .mcap or .db3 files; this has neither");
    } else {
      const YAML::Node root = twin::loadYamlFile(meta, "rosbag2 metadata");
      const twin::YamlField info{root["rosbag2_bagfile_information"], "rosbag2_bagfile_information", meta};
      if (!info.node.IsMap()) info.fail("missing; a rosbag2 metadata.yaml starts with it");
      storage_ = info["storage_identifier"].text();
      const twin::YamlField format = info["compression_format"], mode = info["compression_mode"];
      const std::string compression = format.node.IsDefined() ? format.text() : "";
      const std::string how = mode.node.IsDefined() ? mode.text() : "";
      if (!compression.empty()) {
        if (compression != "zstd") format.fail("'" + compression + "' is not a compression this reader has (zstd)");
        std::string lowered = how;
        std::transform(lowered.begin(), lowered.end(), lowered.begin(), ::tolower);
        if (lowered == "message") message_compression_ = "zstd";
        else if (lowered == "file") file_compression_ = true;
        else if (!lowered.empty() && lowered != "none") mode.fail("expected file, message or none");
      }
      const twin::YamlField rel = info["relative_file_paths"];
      if (!rel.node.IsSequence() || rel.node.size() == 0) rel.fail("expected a list of the bag's files");
      for (std::size_t i = 0; i < rel.node.size(); ++i) {
        // rosbag2 writes its files inside the bag's folder; a name that
        // leaves it (absolute, or through '..') is refused, so a bag cannot
        // make its reader open files elsewhere (the server's data root).
        const fs::path name(rel.at(i).text());
        if (name.is_absolute() || std::any_of(name.begin(), name.end(), [](const fs::path& p) { return p == ".."; }))
          rel.at(i).fail("'" + name.string() + "' is not a file in the bag's folder");
        const std::string f = (fs::path(path) / name).string();
        if (!fs::exists(f)) rel.at(i).fail("names '" + f + "', which is not there");
        files_.push_back(f);
      }
    }
  } else if (fs::exists(path, ec)) {
    files_.push_back(path);
  } else {
    throw std::runtime_error(path + ": no such bag file or folder");
  }
  if (file_compression_) {
    char dir[] = "/tmp/egotwin-bag-XXXXXX";
    if (!mkdtemp(dir)) throw std::runtime_error(path + ": cannot make a folder to inflate the bag's files into");
    inflated_dir_ = dir;
    for (std::string& f : files_) {
      const std::string plain =
          (fs::path(inflated_dir_) / fs::path(endsWith(f, ".zstd") ? f.substr(0, f.size() - 5) : f).filename())
              .string();
      inflateFile(f, plain);
      f = plain;
    }
  }
  for (const std::string& f : files_) {
    const std::string kind = isMcap(f) ? "mcap" : isSqlite(f) ? "sqlite3" : "";
    if (kind.empty()) throw std::runtime_error(f + ": neither MCAP nor SQLite (a rosbag2 file is one of them)");
    if (storage_.empty()) storage_ = kind;
    else if (storage_ != kind)
      throw std::runtime_error(f + ": an " + kind + " file in a bag whose storage is " + storage_);
  }
  // The topics, and a pass for their counts and times.
  for (const std::string& f : files_)
    readBagFile(storage_, f, topics_, false, [this](int topic, std::int64_t t, std::string_view) {
      BagTopic& x = topics_[static_cast<std::size_t>(topic)];
      if (x.messages == 0 || t < x.first_ns) x.first_ns = t;
      if (x.messages == 0 || t > x.last_ns) x.last_ns = t;
      ++x.messages;
    });
}

RosBag::~RosBag() {
  if (!inflated_dir_.empty()) {
    std::error_code ec;
    fs::remove_all(inflated_dir_, ec);
  }
}

const BagTopic* RosBag::topic(std::string_view name) const {
  for (const BagTopic& t : topics_)
    if (t.name == name) return &t;
  return nullptr;
}


void RosBag::messages(const std::vector<int>& wanted, const Visit& visit) const {
  std::vector<char> keep(topics_.size(), wanted.empty() ? 1 : 0);
  for (int i : wanted) keep.at(static_cast<std::size_t>(i)) = 1;
  struct Raw {
    int topic;
    std::int64_t time_ns;
    std::string data;
  };
  std::vector<Raw> all;
  std::vector<BagTopic> topics = topics_;  // the same files in the same order: the same indexes
  for (const std::string& f : files_)
    readBagFile(storage_, f, topics, true, [&](int topic, std::int64_t t, std::string_view data) {
      if (!keep[static_cast<std::size_t>(topic)]) return;
      all.push_back(Raw{topic, t, message_compression_.empty() ? std::string(data) : inflate("zstd", data, 0)});
    });
  std::stable_sort(all.begin(), all.end(), [](const Raw& a, const Raw& b) { return a.time_ns < b.time_ns; });
  for (const Raw& r : all) visit(topics_[static_cast<std::size_t>(r.topic)], r.time_ns, r.data);
}

}  // namespace egotwin::replay
