// replay/dataset/parquet_reader: our own files read back and written again
// byte for byte; pyarrow's files read right where they keep to our subset
// of the format and refused, naming the file and the column, where not.
#include "replay/dataset/parquet_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/readers_python.h"
#include "tests/support/temp_dir.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace egotwin::replay {
namespace {

std::string bytesOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hexBits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  char s[9];
  std::snprintf(s, sizeof s, "%08x", b);
  return s;
}

std::string hexBits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(b));
  return s;
}

// A value as the manifest prints it (floats by their bits).
json printed(const ParquetValue& v) {
  return std::visit(
      [](const auto& x) -> json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::int64_t>) {
          return std::to_string(x);
        } else if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>) {
          return hexBits(x);
        } else if constexpr (std::is_same_v<T, std::vector<float>>) {
          json a = json::array();
          for (float f : x) a.push_back(hexBits(f));
          return a;
        } else {
          return x;
        }
      },
      v);
}

// Every column kind the exports write, with awkward values.
ParquetSchema everyKind() {
  ParquetSchema s;
  s.addFloat32List("observation.state", 5)
      .addFloat32Matrix("action.interleaved", 2, 4)
      .addColumn("timestamp", ParquetType::kFloat32)
      .addColumn("index", ParquetType::kInt64)
      .addColumn("count", ParquetType::kInt32)
      .addColumn("mean", ParquetType::kFloat64)
      .addColumn("valid", ParquetType::kBool)
      .addColumn("task", ParquetType::kString)
      .addColumn("tasks", ParquetType::kStringList)
      .addFloat32List("any");
  return s;
}

std::vector<std::vector<ParquetValue>> everyKindRows(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5, 5);
  const std::vector<std::string> words = {"", "grasp", "日本語", std::string(300, 'x')};
  std::vector<std::vector<ParquetValue>> rows;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<float> state(5), m(8), any(r % 4);
    for (auto& v : state) v = u(rng);
    for (auto& v : m) v = u(rng);
    for (auto& v : any) v = u(rng);
    if (r % 9 == 0) state[0] = std::numeric_limits<float>::quiet_NaN();
    if (r % 9 == 1) state[1] = -0.0f;
    std::vector<std::string> tasks(words.begin(), words.begin() + static_cast<long>(r % 3));
    rows.push_back({state, m, static_cast<float>(r) / 50, static_cast<std::int64_t>(r) - 3,
                    static_cast<std::int32_t>(r * 3), 1.0 / (1.0 + static_cast<double>(r)), r % 2 == 0,
                    words[r % 4], tasks, any});
  }
  return rows;
}

std::string writeFile(const std::string& path, const std::vector<std::vector<ParquetValue>>& rows,
                      ParquetWriteOptions options) {
  options.metadata.insert(options.metadata.begin(), {"huggingface", huggingfaceFeatures(everyKind())});
  ParquetWriter w(path, everyKind(), options);
  for (const auto& r : rows) w.appendRow(r);
  w.close();
  return bytesOf(path);
}

// Write, read, write again: the same bytes, and the values as written.
TEST(ParquetReader, OurFilesRoundTripToIdenticalBytes) {
  test::TempDir dir;
  struct Case {
    std::size_t rows, group_rows, page_bytes;
  };
  for (const Case& k : {Case{0, 0, 1 << 20}, Case{1, 0, 1 << 20}, Case{2000, 0, 1 << 20}, Case{1000, 300, 700}}) {
    SCOPED_TRACE(std::to_string(k.rows) + " rows, groups of " + std::to_string(k.group_rows));
    const auto rows = everyKindRows(k.rows, static_cast<unsigned>(k.rows));
    ParquetWriteOptions options;
    options.row_group_rows = k.group_rows;
    options.page_bytes = k.page_bytes;
    options.metadata = {{"note", "kept"}};
    const std::string first = writeFile((dir.path() / "a.parquet").string(), rows, options);
    const ParquetTable table = readParquet((dir.path() / "a.parquet").string());
    ASSERT_EQ(table.rows(), k.rows);
    ASSERT_EQ(table.schema.size(), everyKind().size());
    for (std::size_t c = 0; c < table.schema.size(); ++c) {
      EXPECT_EQ(table.schema.columns()[c].name, everyKind().columns()[c].name);
      EXPECT_EQ(table.schema.columns()[c].type, everyKind().columns()[c].type);
      EXPECT_EQ(table.schema.columns()[c].list_length, everyKind().columns()[c].list_length);
      EXPECT_EQ(table.schema.columns()[c].matrix_rows, everyKind().columns()[c].matrix_rows);
    }
    for (std::size_t r = 0; r < k.rows; r += 7)
      for (std::size_t c = 0; c < rows[r].size(); ++c)
        EXPECT_EQ(printed(table.columns[c][r]), printed(rows[r][c])) << "row " << r << " column " << c;
    ParquetWriteOptions again = table.writeOptions();
    again.page_bytes = k.page_bytes;
    ParquetWriter w((dir.path() / "b.parquet").string(), table.schema, again);
    for (std::size_t r = 0; r < table.rows(); ++r) w.appendRow(table.row(r));
    w.close();
    EXPECT_TRUE(first == bytesOf((dir.path() / "b.parquet").string())) << "the rewrite differs";
  }
}

// Merge rewrites index columns: read, change one column, write, read again.
TEST(ParquetReader, ARewrittenIndexColumnReadsBack) {
  test::TempDir dir;
  const auto rows = everyKindRows(500, 5);
  writeFile((dir.path() / "a.parquet").string(), rows, {});
  ParquetTable table = readParquet((dir.path() / "a.parquet").string());
  const std::size_t index = table.schema.indexOf("index");
  for (auto& v : table.columns[index]) v = std::get<std::int64_t>(v) + 1000;
  {
    ParquetWriter w((dir.path() / "b.parquet").string(), table.schema, table.writeOptions());
    for (std::size_t r = 0; r < table.rows(); ++r) w.appendRow(table.row(r));
    w.close();
  }
  const ParquetTable back = readParquet((dir.path() / "b.parquet").string());
  for (std::size_t r = 0; r < rows.size(); ++r)
    ASSERT_EQ(std::get<std::int64_t>(back.columns[index][r]), std::get<std::int64_t>(rows[r][3]) + 1000);
  EXPECT_EQ(back.metadata, table.metadata);
}

void expectError(const std::string& path, const std::string& column, const std::string& word) {
  try {
    readParquet(path);
    ADD_FAILURE() << path << ": read, expected a refusal holding '" << word << "'";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    if (!column.empty()) EXPECT_NE(what.find("column '" + column + "'"), std::string::npos) << what;
    EXPECT_NE(what.find(word), std::string::npos) << what;
  }
}

TEST(ParquetReader, BrokenFilesAreRefusedNamingTheFile) {
  test::TempDir dir;
  const std::string path = (dir.path() / "a.parquet").string();
  const std::string bytes = writeFile(path, everyKindRows(50, 1), {});
  auto variant = [&](const std::string& name, const std::string& content) {
    const std::string p = (dir.path() / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  };
  expectError(variant("short.parquet", bytes.substr(0, bytes.size() / 2)), "", "PAR1");
  expectError(variant("text.parquet", "not parquet at all"), "", "PAR1");
  std::string footer_cut = bytes;
  footer_cut[footer_cut.size() - 8] = '\x7F';  // a footer length past the file
  footer_cut[footer_cut.size() - 5] = '\x7F';
  expectError(variant("length.parquet", footer_cut), "", "footer");
  expectError((dir.path() / "missing.parquet").string(), "", "cannot read");

  // Rows that break what the huggingface key declares; a matrix without its shape.
  ParquetSchema any, fixed, matrix;
  any.addFloat32List("x");
  fixed.addFloat32List("x", 3);
  matrix.addFloat32Matrix("m", 2, 2);
  ParquetWriteOptions declared;
  declared.metadata = {{"huggingface", huggingfaceFeatures(fixed)}};
  {
    ParquetWriter w((dir.path() / "declared.parquet").string(), any, declared);
    w.appendRow({std::vector<float>{1, 2, 3}});
    w.appendRow({std::vector<float>{1, 2}});
    w.close();
  }
  expectError((dir.path() / "declared.parquet").string(), "x", "row 1 holds 2 values; the huggingface key declares 3");
  {
    ParquetWriter w((dir.path() / "shape.parquet").string(), matrix);
    w.appendRow({std::vector<float>{1, 2, 3, 4}});
    w.close();
  }
  expectError((dir.path() / "shape.parquet").string(), "m", "no Array2D shape");
  declared.metadata = {{"huggingface", "{not json"}};
  {
    ParquetWriter w((dir.path() / "json.parquet").string(), any, declared);
    w.close();
  }
  expectError((dir.path() / "json.parquet").string(), "", "huggingface");
}

// Files pyarrow writes: read right where they use only our subset, refused
// naming the file and the column where not.
TEST(ParquetReader, PyarrowFilesReadRightOrAreRefused) {
  EGOTWIN_REQUIRE_READERS_PYTHON();
  test::TempDir dir;
  std::string out;
  const std::string script = test::assetsDir() + "/../tests/support/write_parquet_pyarrow.py";
  ASSERT_EQ(test::run("'" + test::readersPython().python + "' '" + script + "' '" + dir.path().string() + "'", out), 0)
      << out;
  std::ifstream in(dir.path() / "manifest.json");
  const json manifest = json::parse(in);
  const ParquetTable table = readParquet((dir.path() / "plain.parquet").string());
  EXPECT_EQ(table.row_group_rows, (std::vector<std::size_t>{256, 256, 188}));
  const json& plain = manifest.at("plain");
  ASSERT_EQ(table.schema.size(), plain.size());
  for (std::size_t c = 0; c < table.schema.size(); ++c) {
    const std::string& name = table.schema.columns()[c].name;
    const json& want = plain.at(name);
    ASSERT_EQ(table.columns[c].size(), want.size()) << name;
    json got = json::array();
    for (const auto& v : table.columns[c]) got.push_back(printed(v));
    EXPECT_EQ(got, want) << name;
  }
  EXPECT_EQ(table.schema.columns()[table.schema.indexOf("tasks")].type, ParquetType::kStringList);
  for (const auto& r : manifest.at("refused"))
    expectError((dir.path() / r.at("file").get<std::string>()).string(), r.at("column"), r.at("word"));
}

}  // namespace
}  // namespace egotwin::replay
