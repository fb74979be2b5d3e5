// replay/parquet_writer's files, read back by readers we did not write:
// hyparquet and arrow-rs's reader (parquet-wasm) under Node.js, installed
// from tests/support/node's lock file, and pyarrow where it is installed.
// Every value is compared exactly (floats by their bits), and so are the
// schema and the statistics.
#include "replay/dataset/parquet_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "tests/support/readers_python.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace egotwin::replay {
namespace {

using test::shellQuote;

// ---- the readers ----


std::string tail(const std::string& s, std::size_t n = 2000) {
  return s.size() <= n ? s : "..." + s.substr(s.size() - n);
}

// "" when the Node.js readers (hyparquet, parquet-wasm) can run, else why
// not. Installs the locked versions with `npm ci` the first time (under a
// lock: ctest runs tests side by side).
const std::string& nodeReadersUnavailable() {
  static const std::string reason = []() -> std::string {
    std::string out;
    if (test::run("node --version", out) != 0)
      return "node not found: install Node.js (scripts/setup.sh does) to read Parquet files back with "
             "hyparquet and parquet-wasm";
    const std::string dir = EGOTWIN_PARQUET_READER_DIR;
    const std::string install =
        "cd " + shellQuote(dir) +
        " && flock .npm-ci.lock sh -c '[ node_modules/.package-lock.json -nt package-lock.json ] || "
        "npm ci --prefer-offline --no-audit --no-fund'";
    if (test::run(install, out) != 0)
      return "hyparquet and parquet-wasm are not installed in " + dir + " and npm ci failed: " + tail(out);
    return std::string();
  }();
  return reason;
}

#define EGOTWIN_REQUIRE_NODE_READERS()                                               \
  do {                                                                               \
    if (!nodeReadersUnavailable().empty()) GTEST_SKIP() << nodeReadersUnavailable(); \
  } while (0)

// What tests/support/node/read_parquet.mjs found in the file; null (and a
// test failure) when it could not read it.
json readWithHyparquet(const std::string& path) {
  const std::string out_json = path + ".hyparquet.json";
  std::string out;
  const std::string command = "node " +
                              shellQuote(std::string(EGOTWIN_PARQUET_READER_DIR) + "/read_parquet.mjs") +
                              " " + shellQuote(path) + " " + shellQuote(out_json);
  if (test::run(command, out) != 0) {
    ADD_FAILURE() << "hyparquet could not read " << path << ":\n" << tail(out);
    return nullptr;
  }
  std::ifstream in(out_json);
  return json::parse(in);
}

// ---- values as the readers print them ----

std::string hex32(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  char s[9];
  std::snprintf(s, sizeof s, "%08x", b);
  return s;
}

std::string hex64(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(b));
  return s;
}

// Every column type, in the order of the schema below.
struct Columns {
  std::vector<std::int64_t> i64;
  std::vector<std::int32_t> i32;
  std::vector<float> f32;
  std::vector<double> f64;
  std::vector<bool> flag;
  std::vector<std::string> text;
  std::vector<std::vector<float>> ragged;  // variable-length lists
  std::vector<std::vector<float>> quad;    // 4 values each
  std::size_t rows() const { return i64.size(); }
};

ParquetSchema everyTypeSchema() {
  ParquetSchema schema;
  schema.addColumn("i64", ParquetType::kInt64)
      .addColumn("i32", ParquetType::kInt32)
      .addColumn("f32", ParquetType::kFloat32)
      .addColumn("f64", ParquetType::kFloat64)
      .addColumn("flag", ParquetType::kBool)
      .addColumn("text", ParquetType::kString)
      .addFloat32List("ragged")
      .addFloat32List("quad", 4);
  return schema;
}

// Random values, with the awkward ones (extremes, -0, infinities, NaN,
// subnormals, empty and long strings, multibyte UTF-8, empty and long lists)
// placed through the rows so that every row group and page sees some.
Columns everyTypeValues(std::size_t rows) {
  std::mt19937_64 rng(20240501);
  std::uniform_int_distribution<std::int64_t> i64(std::numeric_limits<std::int64_t>::min(),
                                                  std::numeric_limits<std::int64_t>::max());
  std::uniform_int_distribution<std::int32_t> i32(std::numeric_limits<std::int32_t>::min(),
                                                  std::numeric_limits<std::int32_t>::max());
  std::normal_distribution<double> normal(0, 1e3);
  std::uniform_int_distribution<int> small(0, 40);
  const std::vector<float> special_f = {0.0f,
                                        -0.0f,
                                        std::numeric_limits<float>::infinity(),
                                        -std::numeric_limits<float>::infinity(),
                                        std::numeric_limits<float>::quiet_NaN(),
                                        std::numeric_limits<float>::denorm_min(),
                                        std::numeric_limits<float>::max(),
                                        std::numeric_limits<float>::lowest()};
  const std::vector<double> special_d = {0.0,
                                         -0.0,
                                         std::numeric_limits<double>::infinity(),
                                         -std::numeric_limits<double>::infinity(),
                                         std::numeric_limits<double>::quiet_NaN(),
                                         std::numeric_limits<double>::denorm_min(),
                                         std::numeric_limits<double>::max(),
                                         0.1};
  const std::vector<std::string> special_s = {
      "",
      "tomato",
      "caf\xc3\xa9 \xe2\x86\x92 \xf0\x9f\x8d\x85",  // é, arrow, tomato emoji
      "quote \" backslash \\ newline \n tab \t",
      std::string("nul\0inside", 10),
      "\xf0\x9f\x8d\x85 first: the largest as unsigned bytes, the smallest as signed"};
  const std::string long_text = std::string(100000, 'x') + "end";
  Columns c;
  for (std::size_t r = 0; r < rows; ++r) {
    const bool special = r % 7 == 3;
    const std::size_t k = r / 7;
    c.i64.push_back(r == 1   ? std::numeric_limits<std::int64_t>::min()
                    : r == 2 ? std::numeric_limits<std::int64_t>::max()
                             : i64(rng));
    c.i32.push_back(r == 4   ? std::numeric_limits<std::int32_t>::min()
                    : r == 5 ? std::numeric_limits<std::int32_t>::max()
                             : i32(rng));
    c.f32.push_back(special ? special_f[k % special_f.size()] : static_cast<float>(normal(rng)));
    c.f64.push_back(special ? special_d[k % special_d.size()] : normal(rng));
    c.flag.push_back(rng() % 3 == 0);
    std::string s;
    for (int i = small(rng); i > 0; --i) s += static_cast<char>('a' + rng() % 26);
    // The long string in the first and last row groups only, so the middle
    // ones get string statistics.
    c.text.push_back(r == 10 || r == rows - 2 ? long_text : special ? special_s[k % special_s.size()] : s);
    std::vector<float> ragged(r % 11 == 0 ? 0 : r % 97 == 5 ? 5000 : small(rng));
    for (auto& v : ragged) v = static_cast<float>(normal(rng));
    if (special && !ragged.empty()) ragged[0] = special_f[k % special_f.size()];
    c.ragged.push_back(ragged);
    std::vector<float> quad(4);
    for (auto& v : quad) v = static_cast<float>(normal(rng));
    c.quad.push_back(quad);
  }
  return c;
}

std::vector<ParquetValue> row(const Columns& c, std::size_t r) {
  return {c.i64[r],  c.i32[r],    c.f32[r], c.f64[r], static_cast<bool>(c.flag[r]),
          c.text[r], c.ragged[r], c.quad[r]};
}

// The values a reader printed for column `name`, checked against `expected`.
const json& columnNamed(const json& read, const std::string& name) {
  for (const auto& c : read.at("columns"))
    if (c.at("name") == name) return c.at("values");
  throw std::out_of_range("the reader printed no column " + name);
}

template <typename T, typename Print>
void expectValues(const json& read, const std::string& name, const std::vector<T>& expected, Print print) {
  const json& got = columnNamed(read, name);
  ASSERT_EQ(got.size(), expected.size()) << name;
  std::size_t mismatches = 0;
  for (std::size_t r = 0; r < expected.size() && mismatches < 5; ++r) {
    const json want = print(expected[r]);
    if (got[r] != want) {
      ++mismatches;
      ADD_FAILURE() << name << " row " << r << ": read " << tail(got[r].dump(), 200) << ", wrote "
                    << tail(want.dump(), 200);
    }
  }
}

json listOf(const std::vector<float>& v) {
  json a = json::array();
  for (float x : v) a.push_back(hex32(x));
  return a;
}

void expectEveryTypeValues(const json& read, const Columns& c) {
  expectValues(read, "i64", c.i64, [](std::int64_t v) { return json(std::to_string(v)); });
  expectValues(read, "i32", c.i32, [](std::int32_t v) { return json(v); });
  expectValues(read, "f32", c.f32, [](float v) { return json(hex32(v)); });
  expectValues(read, "f64", c.f64, [](double v) { return json(hex64(v)); });
  expectValues(read, "flag", c.flag, [](bool v) { return json(v); });
  expectValues(read, "text", c.text, [](const std::string& v) { return json(v); });
  expectValues(read, "ragged", c.ragged, listOf);
  expectValues(read, "quad", c.quad, listOf);
}

// The schema as the Parquet format spells it (parquet.thrift and
// LogicalTypes.md, "Lists"): what a reader must find, element by element.
json schemaElement(const std::string& name, json type, json repetition, json children = nullptr,
                   json converted = nullptr, json logical = nullptr) {
  return {{"name", name},
          {"type", type},
          {"repetition_type", repetition},
          {"num_children", children},
          {"converted_type", converted},
          {"logical_type", logical}};
}

json everyTypeSchemaElements() {
  return json::array({
      schemaElement("schema", nullptr, nullptr, 8),
      schemaElement("i64", "INT64", "OPTIONAL"),
      schemaElement("i32", "INT32", "OPTIONAL"),
      schemaElement("f32", "FLOAT", "OPTIONAL"),
      schemaElement("f64", "DOUBLE", "OPTIONAL"),
      schemaElement("flag", "BOOLEAN", "OPTIONAL"),
      schemaElement("text", "BYTE_ARRAY", "OPTIONAL", nullptr, "UTF8", "STRING"),
      schemaElement("ragged", nullptr, "OPTIONAL", 1, "LIST", "LIST"),
      schemaElement("list", nullptr, "REPEATED", 1),
      schemaElement("element", "FLOAT", "OPTIONAL"),
      schemaElement("quad", nullptr, "OPTIONAL", 1, "LIST", "LIST"),
      schemaElement("list", nullptr, "REPEATED", 1),
      schemaElement("element", "FLOAT", "OPTIONAL"),
  });
}

// Min and max over rows [begin, end) as the format defines them: NaN left
// out, a zero minimum written -0 and a zero maximum +0, strings compared as
// unsigned bytes; null when there is nothing to compare.
template <typename T>
std::pair<json, json> floatRange(const std::vector<T>& values, std::string (*print)(T)) {
  std::vector<T> finite;
  for (T v : values)
    if (!std::isnan(v)) finite.push_back(v);
  if (finite.empty()) return {nullptr, nullptr};
  T lo = *std::min_element(finite.begin(), finite.end());
  T hi = *std::max_element(finite.begin(), finite.end());
  if (lo == 0) lo = -T(0);
  if (hi == 0) hi = T(0);
  return {print(lo), print(hi)};
}

json expectedStatistics(const Columns& c, std::size_t column, std::size_t begin, std::size_t end) {
  auto slice = [&](const auto& v) { return std::vector(v.begin() + begin, v.begin() + end); };
  auto stats = [](json null_count, std::pair<json, json> range) {
    return json{{"null_count", null_count}, {"min_value", range.first}, {"max_value", range.second}};
  };
  switch (column) {
    case 0: {
      const auto v = slice(c.i64);
      return stats("0", {std::to_string(*std::min_element(v.begin(), v.end())),
                         std::to_string(*std::max_element(v.begin(), v.end()))});
    }
    case 1: {
      const auto v = slice(c.i32);
      return stats("0", {*std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())});
    }
    case 2: return stats("0", floatRange<float>(slice(c.f32), hex32));
    case 3: return stats("0", floatRange<double>(slice(c.f64), hex64));
    case 4: {
      const auto v = slice(c.flag);
      return stats("0",
                   {std::count(v.begin(), v.end(), false) == 0, std::count(v.begin(), v.end(), true) > 0});
    }
    case 5: {
      const auto v = slice(c.text);
      // Our writer leaves the range out where a string is longer than 256 bytes.
      if (std::any_of(v.begin(), v.end(), [](const std::string& s) { return s.size() > 256; }))
        return stats("0", {nullptr, nullptr});
      auto less = [](const std::string& a, const std::string& b) {
        return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), [](char x, char y) {
          return static_cast<unsigned char>(x) < static_cast<unsigned char>(y);
        });
      };
      return stats(
          "0", {*std::min_element(v.begin(), v.end(), less), *std::max_element(v.begin(), v.end(), less)});
    }
    default: {
      std::vector<float> all;
      for (const auto& list : slice(column == 6 ? c.ragged : c.quad))
        all.insert(all.end(), list.begin(), list.end());
      return stats(nullptr, floatRange<float>(all, hex32));
    }
  }
}

// ---- the tests ----

TEST(ParquetWriter, EveryColumnTypeReadsBackWithHyparquet) {
  EGOTWIN_REQUIRE_NODE_READERS();
  test::TempDir dir;
  const std::string path = (dir.path() / "every_type.parquet").string();
  const std::size_t rows = 1500, group_rows = 400;
  const Columns c = everyTypeValues(rows);
  ParquetWriteOptions options;
  options.row_group_rows = group_rows;
  options.page_bytes = 2048;  // many pages per column chunk
  options.metadata = {{"note", "key-value metadata, kept in order"}, {"empty", ""}};
  options.created_by = "egotwin version 0.1.0 (test)";
  ParquetWriter writer(path, everyTypeSchema(), options);
  for (std::size_t r = 0; r < rows; ++r) writer.appendRow(row(c, r));
  writer.close();

  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  EXPECT_EQ(read.at("num_rows"), std::to_string(rows));
  EXPECT_EQ(read.at("created_by"), options.created_by);
  // The writer's ARROW:schema first (parquet_readback_test.cc reads it), then ours in order.
  json kv = read.at("key_value_metadata");
  ASSERT_FALSE(kv.empty());
  EXPECT_EQ(kv[0][0], "ARROW:schema");
  kv.erase(kv.begin());
  EXPECT_EQ(kv, json::array({json::array({"note", "key-value metadata, kept in order"}), json::array({"empty", ""})}));
  EXPECT_EQ(read.at("schema"), everyTypeSchemaElements());
  expectEveryTypeValues(read, c);

  // 400, 400, 400, 300 rows; each chunk's statistics over its own rows.
  const json& groups = read.at("row_groups");
  ASSERT_EQ(groups.size(), 4u);
  const std::vector<std::string> leaf_types = {"INT64",   "INT32",      "FLOAT", "DOUBLE",
                                               "BOOLEAN", "BYTE_ARRAY", "FLOAT", "FLOAT"};
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const std::size_t begin = g * group_rows, end = std::min(rows, begin + group_rows);
    EXPECT_EQ(groups[g].at("num_rows"), std::to_string(end - begin)) << "row group " << g;
    const json& chunks = groups[g].at("columns");
    ASSERT_EQ(chunks.size(), 8u);
    for (std::size_t k = 0; k < chunks.size(); ++k) {
      const json& chunk = chunks[k];
      SCOPED_TRACE("row group " + std::to_string(g) + ", column " + std::to_string(k));
      EXPECT_EQ(chunk.at("type"), leaf_types[k]);
      EXPECT_EQ(chunk.at("codec"), "UNCOMPRESSED");
      EXPECT_EQ(chunk.at("statistics"), expectedStatistics(c, k, begin, end));
      if (k == 5 && (g == 1 || g == 2)) {
        EXPECT_FALSE(chunk.at("statistics").at("min_value").is_null());
      }
      std::size_t values = end - begin;  // a level pair per element, one per empty list
      if (k >= 6) {
        values = 0;
        for (std::size_t r = begin; r < end; ++r)
          values += std::max<std::size_t>(1, (k == 6 ? c.ragged : c.quad)[r].size());
      }
      EXPECT_EQ(chunk.at("num_values"), std::to_string(values));
      EXPECT_EQ(chunk.at("path_in_schema"), k >= 6
                                                ? json::array({k == 6 ? "ragged" : "quad", "list", "element"})
                                                : json::array({everyTypeSchemaElements()[k + 1].at("name")}));
    }
  }
}

// A LeRobot v2.1 episode's columns (docs/parquet.md): default options, so
// one row group whose list chunks span several 1 MiB pages.
TEST(ParquetWriter, LeRobotEpisodeReadsBackWithHyparquet) {
  EGOTWIN_REQUIRE_NODE_READERS();
  test::TempDir dir;
  const std::string path = (dir.path() / "data/chunk-000/episode_000000.parquet").string();
  ParquetSchema schema;
  schema.addFloat32List("observation.state", 58)
      .addFloat32List("action", 64)  // a [2, 32] array, row-major
      .addColumn("timestamp", ParquetType::kFloat32)
      .addColumn("frame_index", ParquetType::kInt64)
      .addColumn("episode_index", ParquetType::kInt64)
      .addColumn("index", ParquetType::kInt64)
      .addColumn("task_index", ParquetType::kInt64);
  ParquetWriteOptions options;
  options.metadata = {{"huggingface", huggingfaceFeatures(schema)}};
  const std::size_t rows = 6000;
  const double fps = 30;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-3.2f, 3.2f);
  std::vector<std::vector<float>> state(rows, std::vector<float>(58)), action(rows, std::vector<float>(64));
  ParquetWriter writer(path, schema, options);
  EXPECT_FALSE(fs::exists(path));  // nothing at the path until it is whole
  for (std::size_t r = 0; r < rows; ++r) {
    for (auto& v : state[r]) v = u(rng);
    for (auto& v : action[r]) v = u(rng);
    const auto i = static_cast<std::int64_t>(r);
    writer.appendRow(
        {state[r], action[r], static_cast<float>(r / fps), i, std::int64_t{0}, i + 1000, std::int64_t{2}});
  }
  EXPECT_EQ(writer.rows(), rows);
  writer.close();
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(fs::path(path).parent_path()), fs::directory_iterator{}), 1)
      << "a temporary file was left beside " << path;

  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  ASSERT_EQ(read.at("row_groups").size(), 1u);
  EXPECT_EQ(read.at("num_rows"), std::to_string(rows));
  expectValues(read, "observation.state", state, listOf);
  expectValues(read, "action", action, listOf);
  std::vector<std::int64_t> frame(rows);
  for (std::size_t r = 0; r < rows; ++r) frame[r] = static_cast<std::int64_t>(r);
  expectValues(read, "frame_index", frame, [](std::int64_t v) { return json(std::to_string(v)); });
  expectValues(read, "index", frame, [](std::int64_t v) { return json(std::to_string(v + 1000)); });
  expectValues(read, "timestamp", frame,
               [&](std::int64_t v) { return json(hex32(static_cast<float>(v / fps))); });
  EXPECT_EQ(read.at("schema")[1], schemaElement("observation.state", nullptr, "OPTIONAL", 1, "LIST", "LIST"));
  EXPECT_EQ(read.at("row_groups")[0].at("columns")[0].at("path_in_schema"),
            json::array({"observation.state", "list", "element"}));

  // The features HF datasets stores in its own Parquet files
  // (datasets.Features.to_dict: Value and Sequence with _type), schema order.
  const json& kv = read.at("key_value_metadata");
  ASSERT_EQ(kv.size(), 2u);
  EXPECT_EQ(kv[0][0], "ARROW:schema");
  EXPECT_EQ(kv[1][0], "huggingface");
  const json hf = json::parse(kv[1][1].get<std::string>());
  const json value_f32 = {{"dtype", "float32"}, {"_type", "Value"}};
  const json value_i64 = {{"dtype", "int64"}, {"_type", "Value"}};
  const json want = {
      {"info",
       {{"features",
         {{"observation.state", {{"feature", value_f32}, {"length", 58}, {"_type", "Sequence"}}},
          {"action", {{"feature", value_f32}, {"length", 64}, {"_type", "Sequence"}}},
          {"timestamp", value_f32},
          {"frame_index", value_i64},
          {"episode_index", value_i64},
          {"index", value_i64},
          {"task_index", value_i64}}}}}};
  EXPECT_EQ(hf, want);
  const auto ordered = nlohmann::ordered_json::parse(kv[1][1].get<std::string>());
  std::vector<std::string> order;
  for (const auto& [name, feature] : ordered["info"]["features"].items()) order.push_back(name);
  EXPECT_EQ(order, (std::vector<std::string>{"observation.state", "action", "timestamp", "frame_index",
                                             "episode_index", "index", "task_index"}));
}

// The format's rules for float statistics (parquet.thrift, Statistics), with
// the bits written out by hand: NaN never a bound, a zero minimum -0, a
// zero maximum +0, no bounds where every value is NaN.
TEST(ParquetWriter, FloatStatisticsFollowTheZeroAndNanRules) {
  EGOTWIN_REQUIRE_NODE_READERS();
  test::TempDir dir;
  const std::string path = (dir.path() / "stats.parquet").string();
  ParquetSchema schema;
  schema.addColumn("a", ParquetType::kFloat32)
      .addColumn("b", ParquetType::kFloat64)
      .addColumn("c", ParquetType::kFloat32)
      .addFloat32List("d");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ParquetWriter writer(path, schema);
  writer.appendRow({nan, static_cast<double>(nan), nan, std::vector<float>{nan}});
  writer.appendRow({0.0f, -3.0, nan, std::vector<float>{}});
  writer.appendRow({2.5f, -0.0, nan, std::vector<float>{0.0f, -1.0f}});
  writer.close();
  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  const json& chunks = read.at("row_groups").at(0).at("columns");
  EXPECT_EQ(chunks[0].at("statistics"),
            (json{{"null_count", "0"}, {"min_value", "80000000"}, {"max_value", "40200000"}}));
  EXPECT_EQ(
      chunks[1].at("statistics"),
      (json{{"null_count", "0"}, {"min_value", "c008000000000000"}, {"max_value", "0000000000000000"}}));
  EXPECT_EQ(chunks[2].at("statistics"),
            (json{{"null_count", "0"}, {"min_value", nullptr}, {"max_value", nullptr}}));
  EXPECT_EQ(chunks[3].at("statistics"),
            (json{{"null_count", nullptr}, {"min_value", "bf800000"}, {"max_value", "00000000"}}));
  EXPECT_EQ(columnNamed(read, "d"), (json{{"7fc00000"}, json::array(), {"00000000", "bf800000"}}));
}

TEST(ParquetWriter, FileWithoutRowsHasTheSchemaAndNoRowGroup) {
  EGOTWIN_REQUIRE_NODE_READERS();
  test::TempDir dir;
  const std::string path = (dir.path() / "empty.parquet").string();
  ParquetWriter(path, everyTypeSchema()).close();
  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  EXPECT_EQ(read.at("num_rows"), "0");
  EXPECT_EQ(read.at("row_groups").size(), 0u);
  EXPECT_EQ(read.at("schema"), everyTypeSchemaElements());
}

// One row per page and per row group: the smallest units a reader meets.
TEST(ParquetWriter, RowGroupsOfOneRowReadBack) {
  EGOTWIN_REQUIRE_NODE_READERS();
  test::TempDir dir;
  const std::string path = (dir.path() / "tiny.parquet").string();
  const Columns c = everyTypeValues(23);
  ParquetWriteOptions options;
  options.row_group_rows = 1;
  options.page_bytes = 0;
  ParquetWriter writer(path, everyTypeSchema(), options);
  for (std::size_t r = 0; r < c.rows(); ++r) writer.appendRow(row(c, r));
  writer.close();
  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  EXPECT_EQ(read.at("row_groups").size(), c.rows());
  expectEveryTypeValues(read, c);
}

TEST(ParquetWriter, BadRowsThrowNamingTheColumnAndAppendNothing) {
  test::TempDir dir;
  const std::string path = (dir.path() / "bad.parquet").string();
  ParquetWriter writer(path, everyTypeSchema());
  const Columns c = everyTypeValues(3);
  writer.appendRow(row(c, 0));
  auto expectThrowMentioning = [&](std::vector<ParquetValue> values, const std::string& text) {
    try {
      writer.appendRow(values);
      ADD_FAILURE() << "no exception; expected one mentioning " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  auto bad = row(c, 1);
  bad[0] = std::int32_t{7};  // an int32 for the int64 column
  expectThrowMentioning(bad, "column 'i64' (int64): got a int32 value");
  bad = row(c, 1);
  bad[7] = std::vector<float>{1, 2, 3};
  expectThrowMentioning(bad, "column 'quad' (list<float32>): 3 values, expected 4");
  bad = row(c, 1);
  bad[5] = std::string("\xc3\x28");  // a lead byte without its continuation
  expectThrowMentioning(bad, "column 'text' (string): not UTF-8");
  bad[5] = std::string("\xed\xa0\x80");  // a UTF-16 surrogate, encoded
  expectThrowMentioning(bad, "not UTF-8");
  bad[5] = std::string("\xc0\xaf");  // an overlong '/'
  expectThrowMentioning(bad, "not UTF-8");
  bad[5] = std::string("ok\xe2\x82");  // cut short at the end
  expectThrowMentioning(bad, "not UTF-8");
  expectThrowMentioning({std::int64_t{1}}, "1 values, expected 8");
  EXPECT_EQ(writer.rows(), 1u);
  writer.appendRow(row(c, 2));
  writer.close();
  EXPECT_THROW(writer.appendRow(row(c, 0)), std::logic_error);
  EXPECT_THROW(writer.close(), std::logic_error);

  if (!nodeReadersUnavailable().empty())
    GTEST_SKIP() << "the throws are checked; " << nodeReadersUnavailable();
  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  Columns want;
  for (std::size_t r : {0, 2}) {
    want.i64.push_back(c.i64[r]);
    want.i32.push_back(c.i32[r]);
    want.f32.push_back(c.f32[r]);
    want.f64.push_back(c.f64[r]);
    want.flag.push_back(c.flag[r]);
    want.text.push_back(c.text[r]);
    want.ragged.push_back(c.ragged[r]);
    want.quad.push_back(c.quad[r]);
  }
  expectEveryTypeValues(read, want);
}

TEST(ParquetWriter, WritesAtomicallyAndNamesThePathInErrors) {
  test::TempDir dir;
  const std::string path = (dir.path() / "out.parquet").string();
  ParquetSchema schema;
  schema.addColumn("x", ParquetType::kInt64);
  {
    ParquetWriter writer(path, schema);
    writer.appendRow({std::int64_t{1}});
    EXPECT_FALSE(fs::exists(path));
  }  // destroyed unclosed: no file, no temporary
  EXPECT_TRUE(fs::is_empty(dir.path()));

  {
    ParquetWriter writer(path, schema);
    writer.appendRow({std::int64_t{1}});
    writer.close();
  }
  // The bytes at both ends: "PAR1", and before the last one the footer's length.
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 12u);
  EXPECT_EQ(bytes.substr(0, 4), "PAR1");
  EXPECT_EQ(bytes.substr(bytes.size() - 4), "PAR1");
  std::uint32_t footer = 0;
  for (int i = 0; i < 4; ++i)
    footer |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[bytes.size() - 8 + i])) << (8 * i);
  EXPECT_LT(footer, bytes.size() - 12);
  // One page: its 8 values sit just before the footer.
  std::int64_t value;
  std::memcpy(&value, bytes.data() + bytes.size() - 8 - footer - 8, 8);
  EXPECT_EQ(value, 1);

  // A parent that is a file: the error names the path.
  const std::string blocked = dir.write("plain_file", "x") + "/out.parquet";
  try {
    ParquetWriter writer(blocked, schema);
    ADD_FAILURE() << "no exception for " << blocked;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(blocked), std::string::npos) << e.what();
  }
  ParquetWriteOptions twice;
  twice.metadata = {{"k", "1"}, {"k", "2"}};
  EXPECT_THROW(ParquetWriter(path, schema, twice), std::invalid_argument);
  EXPECT_THROW(ParquetWriter(path, ParquetSchema()), std::invalid_argument);
}

TEST(ParquetWriter, SchemaRejectsUnnamedAndRepeatedColumns) {
  ParquetSchema schema;
  schema.addColumn("a", ParquetType::kInt64).addFloat32List("b", 3);
  EXPECT_THROW(schema.addColumn("", ParquetType::kInt32), std::invalid_argument);
  EXPECT_THROW(schema.addColumn("a", ParquetType::kInt32), std::invalid_argument);
  EXPECT_THROW(schema.addFloat32List("c", -1), std::invalid_argument);
  EXPECT_EQ(schema.size(), 2u);
  EXPECT_EQ(schema.indexOf("b"), 1u);
  EXPECT_EQ(schema.columns()[1].list_length, 3);
  try {
    schema.indexOf("z");
    ADD_FAILURE() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("the columns are a, b"), std::string::npos) << e.what();
  }
}

// Writes a file of every column type and checks what `reader` (a command
// taking IN.parquet OUT.json and printing num_rows, types, nullable and
// columns as tests/support/read_parquet_pyarrow.py does) found in it.
void expectEveryTypeReadsBackWith(const std::string& reader) {
  test::TempDir dir;
  const std::string path = (dir.path() / "every_type.parquet").string();
  const Columns c = everyTypeValues(900);
  ParquetWriteOptions options;
  options.row_group_rows = 250;
  options.page_bytes = 4096;
  ParquetWriter writer(path, everyTypeSchema(), options);
  for (std::size_t r = 0; r < c.rows(); ++r) writer.appendRow(row(c, r));
  writer.close();
  const std::string out_json = path + ".read.json";
  std::string out;
  ASSERT_EQ(test::run(reader + " " + shellQuote(path) + " " + shellQuote(out_json), out), 0) << tail(out);
  std::ifstream in(out_json);
  const json read = json::parse(in);
  EXPECT_EQ(read.at("num_rows"), std::to_string(c.rows()));
  json types = json::array();
  const ParquetSchema schema = everyTypeSchema();
  // A fixed length comes back from the ARROW:schema entry as a fixed-size list.
  for (const auto& column : schema.columns())
    types.push_back(std::string(toString(column.type)) +
                    (column.list_length > 0 ? "[" + std::to_string(column.list_length) + "]" : ""));
  EXPECT_EQ(read.at("types"), types);
  EXPECT_EQ(read.at("nullable"), json(std::vector<bool>(schema.size(), true)));  // all OPTIONAL
  expectEveryTypeValues(read, c);
}

// arrow-rs's reader (parquet-wasm): a reader of the Arrow family, stricter
// about the footer and page headers than hyparquet.
TEST(ParquetWriter, EveryColumnTypeReadsBackWithArrowRs) {
  EGOTWIN_REQUIRE_NODE_READERS();
  expectEveryTypeReadsBackWith(
      "node " + shellQuote(std::string(EGOTWIN_PARQUET_READER_DIR) + "/read_parquet_arrow.mjs"));
}

// A [2, 32] matrix per row (LeRobot's action.interleaved) as
// list<list<float32>>: nested lists in both readers, the five schema
// elements of a LIST inside a LIST, Array2D in the huggingface features;
// the columns after it still read right.
TEST(ParquetWriter, MatricesReadBackAsNestedListsWithBothReaders) {
  EGOTWIN_REQUIRE_NODE_READERS();
  test::TempDir dir;
  const std::string path = (dir.path() / "m.parquet").string();
  ParquetSchema schema;
  schema.addColumn("frame_index", ParquetType::kInt64)
      .addFloat32Matrix("action.interleaved", 2, 32)
      .addFloat32List("after", 3);
  EXPECT_THROW(ParquetSchema().addFloat32Matrix("bad", 0, 3), std::invalid_argument);
  ParquetWriteOptions options;
  options.row_group_rows = 128;
  options.page_bytes = 4096;  // several pages per group
  options.metadata = {{"huggingface", huggingfaceFeatures(schema)}};
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1, 1);
  const std::size_t rows = 500;
  std::vector<std::vector<float>> m(rows, std::vector<float>(64)), after(rows, std::vector<float>(3));
  {
    ParquetWriter writer(path, schema, options);
    for (std::size_t r = 0; r < rows; ++r) {
      for (auto& v : m[r]) v = u(rng);
      for (auto& v : after[r]) v = u(rng);
      writer.appendRow({static_cast<std::int64_t>(r), m[r], after[r]});
    }
    EXPECT_THROW(writer.appendRow({std::int64_t{0}, std::vector<float>(63), after[0]}), std::invalid_argument);
    writer.close();
  }
  auto nested = [](const std::vector<float>& v) {
    json rows_json = json::array();
    for (int i = 0; i < 2; ++i)
      rows_json.push_back(listOf(std::vector<float>(v.begin() + 32 * i, v.begin() + 32 * (i + 1))));
    return rows_json;
  };
  const json read = readWithHyparquet(path);
  ASSERT_FALSE(read.is_null());
  expectValues(read, "action.interleaved", m, nested);
  expectValues(read, "after", after, listOf);
  EXPECT_EQ(read.at("row_groups").size(), 4u);
  EXPECT_EQ(read.at("schema"),
            json::array({schemaElement("schema", nullptr, nullptr, 3), schemaElement("frame_index", "INT64", "OPTIONAL"),
                         schemaElement("action.interleaved", nullptr, "OPTIONAL", 1, "LIST", "LIST"),
                         schemaElement("list", nullptr, "REPEATED", 1),
                         schemaElement("element", nullptr, "OPTIONAL", 1, "LIST", "LIST"),
                         schemaElement("list", nullptr, "REPEATED", 1), schemaElement("element", "FLOAT", "OPTIONAL"),
                         schemaElement("after", nullptr, "OPTIONAL", 1, "LIST", "LIST"),
                         schemaElement("list", nullptr, "REPEATED", 1), schemaElement("element", "FLOAT", "OPTIONAL")}));
  EXPECT_EQ(read.at("row_groups")[0].at("columns")[1].at("path_in_schema"),
            json::array({"action.interleaved", "list", "element", "list", "element"}));
  const json hf = json::parse(huggingfaceFeatures(schema));
  EXPECT_EQ(hf["info"]["features"]["action.interleaved"],
            json({{"shape", {2, 32}}, {"dtype", "float32"}, {"_type", "Array2D"}}));

  // arrow-rs: a List<List<Float32>> column with the same values.
  const std::string out_json = path + ".arrow.json";
  std::string out;
  ASSERT_EQ(test::run("node " + shellQuote(std::string(EGOTWIN_PARQUET_READER_DIR) + "/read_parquet_arrow.mjs") +
                          " " + shellQuote(path) + " " + shellQuote(out_json),
                      out),
            0)
      << tail(out);
  std::ifstream in(out_json);
  const json arrow = json::parse(in);
  EXPECT_EQ(arrow.at("types")[1], "List<List<Float32>>");
  const json& values = arrow.at("columns")[1].at("values");
  ASSERT_EQ(values.size(), rows);
  for (std::size_t r = 0; r < rows; r += 37) EXPECT_EQ(values[r], nested(m[r])) << "row " << r;
}

// pyarrow, the reader HF datasets and LeRobot use (Debian 12 packages none:
// EGOTWIN_PYTHON names a python that has it, tests/support/readers_python.h).
TEST(ParquetWriter, EveryColumnTypeReadsBackWithPyarrow) {
  EGOTWIN_REQUIRE_READERS_PYTHON();
  expectEveryTypeReadsBackWith(shellQuote(test::readersPython().python) + " " +
                               shellQuote(test::assetsDir() + "/../tests/support/read_parquet_pyarrow.py"));
}

}  // namespace
}  // namespace egotwin::replay
