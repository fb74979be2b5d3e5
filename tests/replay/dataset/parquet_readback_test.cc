// replay/dataset/parquet_writer's files read back with the types they were
// declared with, by pyarrow and HF `datasets` (tests/support/
// check_parquet_declared.py builds the expected types itself): every column
// kind the LeRobot exports use, over several row groups and pages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include <nlohmann/json.hpp>

#include "replay/dataset/arrow_schema.h"
#include "replay/dataset/parquet_writer.h"
#include "tests/support/readers_python.h"
#include "tests/support/temp_dir.h"
#include "twin/base64.h"

using nlohmann::json;

namespace egotwin::replay {
namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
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

json specValue(const ParquetValue& v) {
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

// What the checker is told: each column's kind and the values written.
json spec(const ParquetSchema& schema, const std::vector<std::vector<ParquetValue>>& rows) {
  json columns = json::array();
  for (std::size_t c = 0; c < schema.size(); ++c) {
    const auto& col = schema.columns()[c];
    json j = {{"name", col.name}, {"kind", toString(col.type)}};
    if (col.type == ParquetType::kFloat32List) j["length"] = col.list_length;
    if (col.matrix_rows > 0) {
      j["kind"] = "matrix";
      j["shape"] = {col.matrix_rows, col.list_length / col.matrix_rows};
    }
    json values = json::array();
    for (const auto& row : rows) values.push_back(specValue(row[c]));
    j["values"] = values;
    columns.push_back(j);
  }
  return {{"columns", columns}};
}

// The columns of a LeRobot export (v2.1 episodes, v3.0 data and episode
// files) and the other scalar kinds, with extreme and special values.
ParquetSchema everyKind() {
  ParquetSchema s;
  s.addFloat32List("observation.state", 7)
      .addFloat32Matrix("action.interleaved", 2, 3)
      .addColumn("timestamp", ParquetType::kFloat32)
      .addColumn("index", ParquetType::kInt64)
      .addColumn("task", ParquetType::kString)
      .addColumn("tasks", ParquetType::kStringList)
      .addFloat32List("stats/any_length")
      .addColumn("count32", ParquetType::kInt32)
      .addColumn("mean", ParquetType::kFloat64)
      .addColumn("valid", ParquetType::kBool);
  return s;
}

std::vector<std::vector<ParquetValue>> everyKindRows(std::size_t n) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> u(-3, 3);
  const float specials[] = {-0.0f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::denorm_min()};
  const std::vector<std::string> words = {"pick", "", "place the cup", "ü→日本"};
  std::vector<std::vector<ParquetValue>> rows;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<float> state(7), matrix(6), any(r % 5);
    for (auto& v : state) v = u(rng);
    for (auto& v : matrix) v = u(rng);
    for (auto& v : any) v = u(rng);
    state[r % 7] = specials[r % 4];
    std::vector<std::string> tasks(words.begin(), words.begin() + static_cast<long>(r % 4));  // empty at r % 4 == 0
    const std::int64_t index = r == 1 ? std::numeric_limits<std::int64_t>::min()
                                      : (r == 2 ? std::numeric_limits<std::int64_t>::max() : std::int64_t(r));
    rows.push_back({state, matrix, static_cast<float>(r) / 30.0f, index, words[r % 4], tasks, any,
                    static_cast<std::int32_t>(r * 7 - 100), std::sqrt(static_cast<double>(r)), r % 3 == 0});
  }
  return rows;
}

void writeFile(const std::string& path, const ParquetSchema& schema, const std::vector<std::vector<ParquetValue>>& rows,
               ParquetWriteOptions options) {
  options.metadata = {{"huggingface", huggingfaceFeatures(schema)}};
  ParquetWriter writer(path, schema, options);
  for (const auto& row : rows) writer.appendRow(row);
  writer.close();
}

void expectDeclaredTypes(const std::string& path, const json& expected) {
  const std::string spec_path = path + ".spec.json";
  std::ofstream(spec_path) << expected.dump();
  std::string out;
  const std::string checker = test::assetsDir() + "/../tests/support/check_parquet_declared.py";
  // The datasets cache inside the test's folder, no network.
  const std::string env = "HF_DATASETS_CACHE=" + quoted(path + ".hf-cache") + " HF_HUB_OFFLINE=1 ";
  const int rc = test::run(env + quoted(test::readersPython().python) + " " + quoted(checker) + " " + quoted(path) +
                               " " + quoted(spec_path),
                           out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("ok"), std::string::npos) << out;
}

TEST(ParquetReadBack, EveryColumnKindHasItsDeclaredTypeInPyarrowAndDatasets) {
  EGOTWIN_REQUIRE_READERS_PYTHON();
  test::TempDir dir;
  const std::string path = (dir.path() / "every_kind.parquet").string();
  const auto rows = everyKindRows(300);
  ParquetWriteOptions options;
  options.row_group_rows = 128;  // three groups, the last short
  options.page_bytes = 512;      // many pages per chunk
  writeFile(path, everyKind(), rows, options);
  expectDeclaredTypes(path, spec(everyKind(), rows));
}

// One row group, one page, and a file with no rows: the schema alone.
TEST(ParquetReadBack, OneRowAndNoRowsKeepTheDeclaredTypes) {
  EGOTWIN_REQUIRE_READERS_PYTHON();
  test::TempDir dir;
  const auto one = everyKindRows(1);
  writeFile((dir.path() / "one.parquet").string(), everyKind(), one, {});
  expectDeclaredTypes((dir.path() / "one.parquet").string(), spec(everyKind(), one));
  writeFile((dir.path() / "none.parquet").string(), everyKind(), {}, {});
  expectDeclaredTypes((dir.path() / "none.parquet").string(), spec(everyKind(), {}));
}

// The ARROW:schema entry decodes, with pyarrow, to the schema HF datasets
// itself builds for the same features (Features.arrow_schema).
TEST(ParquetReadBack, ArrowSchemaEntryIsTheSchemaDatasetsBuilds) {
  EGOTWIN_REQUIRE_READERS_PYTHON();
  test::TempDir dir;
  const std::string entry = (dir.path() / "entry.b64").string();
  std::ofstream(entry) << arrowSchemaMetadata(everyKind());
  const std::string script =
      "import base64,datasets,json,pyarrow as pa,sys\n"
      "got = pa.ipc.read_schema(pa.py_buffer(base64.b64decode(open(sys.argv[1]).read())))\n"
      "want = datasets.Features.from_dict(json.loads(sys.argv[2])['info']['features']).arrow_schema\n"
      "bad = [f'{g} != {w}' for g, w in zip(got, want) if g != w]\n"
      "print('\\n'.join(bad) or ('ok' if len(got) == len(want) else 'field count'))\n"
      "sys.exit(1 if bad or len(got) != len(want) else 0)\n";
  std::string out;
  EXPECT_EQ(test::run(quoted(test::readersPython().python) + " -c " + quoted(script) + " " + quoted(entry) + " " +
                          quoted(huggingfaceFeatures(everyKind())),
                      out),
            0)
      << out;
  EXPECT_EQ(twin::base64Encode("ab"), "YWI=");
  EXPECT_EQ(twin::base64Encode("abc"), "YWJj");
  EXPECT_EQ(twin::base64Encode("a"), "YQ==");
}

TEST(ParquetReadBack, ArrowSchemaKeyIsTheWritersOwn) {
  test::TempDir dir;
  ParquetSchema schema;
  schema.addColumn("a", ParquetType::kInt64);
  ParquetWriteOptions options;
  options.metadata = {{"ARROW:schema", "x"}};
  EXPECT_THROW(ParquetWriter((dir.path() / "a.parquet").string(), schema, options), std::invalid_argument);
}

}  // namespace
}  // namespace egotwin::replay
