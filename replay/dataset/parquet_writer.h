// A Parquet file writer of our own (Debian 12 packages no Arrow or Parquet
// library): PLAIN values, uncompressed data pages v1, a Thrift compact footer
// (docs/parquet.md says which part of the format and why).
//
// Ports: in  a ParquetSchema (named, typed columns) and rows appended in
//            schema order;
//        out one .parquet file, written under a temporary name
//            (twin/atomic_file.h) and renamed into place by close().
// Called by the dataset writers (a LeRobot v2.1 episode is one such file);
// the tests read its files back with an independent reader.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace parquet {
struct RowGroupRecord;  // parquet_format.h
}

// The column types we write, each OPTIONAL, list elements too, as pyarrow
// writes the nullable fields HF `datasets` declares (its features only match
// nullable fields); no value is ever null:
//   kInt64, kInt32    INT64 / INT32, no logical type
//   kFloat32, kFloat64 FLOAT / DOUBLE
//   kBool             BOOLEAN
//   kString           BYTE_ARRAY, logical type STRING (UTF-8, checked)
//   kFloat32List      the standard three-level LIST of FLOAT:
//                     `optional group <name> (LIST) { repeated group list {
//                     optional float element; } }`, the layout pyarrow
//                     writes for list<float32> and fixed_size_list<float32>.
//                     With matrix_rows > 0 the same LIST nested twice,
//                     list<list<float32>>: a fixed [rows, cols] array, as
//                     HF `datasets` stores an Array2D (its storage type is
//                     nested lists) and LeRobot a feature of shape [rows, cols].
//   kStringList       the same LIST of STRING elements (list<string>).
//   kFloat64List, kInt64List  LISTs of DOUBLE / INT64: flat (list<double>),
//                     or nested as the column's `dims` say, each level a
//                     LIST (list<list<list<double>>> for dims {3, 1, 1}),
//                     as pyarrow types nested Python lists of numbers.
enum class ParquetType {
  kInt64, kInt32, kFloat32, kFloat64, kBool, kString, kFloat32List, kStringList, kFloat64List, kInt64List
};
const char* toString(ParquetType type);  // "int64", "int32", "float32", ..., "list<string>"

struct ParquetColumn {
  std::string name;
  ParquetType type = ParquetType::kInt64;
  // kFloat32List: values in every row, checked on append; 0 for any number
  // (empty lists included). Parquet itself has no fixed-size list: the length
  // reaches readers through the ARROW:schema entry (arrow_schema.h) and
  // huggingfaceFeatures() below.
  int list_length = 0;
  // kFloat32List: > 0 writes the values as matrix_rows lists of
  // list_length / matrix_rows each (addFloat32Matrix); 0 a flat list.
  int matrix_rows = 0;
  // kFloat64List, kInt64List: the fixed sizes of the nested lists,
  // outermost first (each row a row-major vector of their product); empty:
  // one flat list of any length.
  std::vector<int> dims;
};

class ParquetSchema {
 public:
  // Names must be non-empty and unique (std::invalid_argument otherwise).
  ParquetSchema& addColumn(const std::string& name, ParquetType type);
  ParquetSchema& addFloat32List(const std::string& name, int length = 0);
  // A fixed [rows, cols] float32 array per row (both positive), appended as
  // one row-major std::vector<float> of rows * cols values.
  ParquetSchema& addFloat32Matrix(const std::string& name, int rows, int cols);
  // A list of `element` values: kFloat64 and kInt64 nested as `dims` (empty:
  // flat, any length), kString flat only. Throws std::invalid_argument for
  // another element type, a size that is not positive, or strings nested.
  ParquetSchema& addList(const std::string& name, ParquetType element, std::vector<int> dims = {});

  const std::vector<ParquetColumn>& columns() const { return columns_; }
  std::size_t size() const { return columns_.size(); }
  // Throws std::out_of_range naming the columns there are.
  std::size_t indexOf(const std::string& name) const;

 private:
  std::vector<ParquetColumn> columns_;
};

// One cell; its alternative must be the column's type exactly (an int32_t
// is not taken for an int64 column). kFloat32List takes std::vector<float>,
// kStringList std::vector<std::string>.
using ParquetValue = std::variant<std::int64_t, std::int32_t, float, double, bool, std::string, std::vector<float>,
                                  std::vector<std::string>, std::vector<double>, std::vector<std::int64_t>>;

struct ParquetWriteOptions {
  // Rows per row group; 0 puts every row in one group.
  std::size_t row_group_rows = 0;
  // A data page ends at the first row boundary past this many value bytes.
  std::size_t page_bytes = std::size_t{1} << 20;
  // File key-value metadata, in this order (keys unique), after the
  // `ARROW:schema` entry the writer puts first (a key of that name is refused).
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string created_by = "egotwin version 0.1.0";
};

// Writes one file. Rows are kept in memory until their row group is full,
// then written out; close() writes the last group and the footer and renames
// the file into place. A writer destroyed before close() removes its
// temporary file and leaves nothing at `path`.
class ParquetWriter {
 public:
  // Opens a temporary beside `path` (twin/atomic_file.h; the parent folders
  // created). Throws std::runtime_error naming the path when it cannot,
  // std::invalid_argument for an empty schema or repeated metadata keys.
  ParquetWriter(std::string path, ParquetSchema schema, ParquetWriteOptions options = {});
  ~ParquetWriter();
  ParquetWriter(const ParquetWriter&) = delete;
  ParquetWriter& operator=(const ParquetWriter&) = delete;

  // One value per column, in schema order. Throws std::invalid_argument
  // naming the column (wrong count, wrong type, a fixed-length list of
  // another length, a string that is not UTF-8) and then appends nothing.
  void appendRow(const std::vector<ParquetValue>& row);

  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }
  const ParquetSchema& schema() const { return schema_; }

  // Writes what is left and the footer, then renames the file into place.
  // Throws std::runtime_error naming the path; appending after close() is a
  // std::logic_error.
  void close();

 private:
  struct ColumnBuffer;

  void flushRowGroup();
  void writeBytes(const std::string& bytes);
  void fail(const std::string& what);

  std::string path_;
  ParquetSchema schema_;
  ParquetWriteOptions options_;
  std::optional<twin::AtomicFile> file_;  // the temporary out_ writes
  std::ofstream out_;
  std::uint64_t offset_ = 0;  // bytes written so far
  std::vector<std::unique_ptr<ColumnBuffer>> buffers_;
  std::vector<parquet::RowGroupRecord> row_groups_;
  std::size_t rows_ = 0;
  std::size_t group_rows_ = 0;  // rows in the row group being filled
  bool closed_ = false;
};

// The "huggingface" metadata value that HF `datasets` (and so LeRobot)
// turns back into Features: {"info": {"features": {name: ...}}} in schema
// order, Value(dtype) for scalars, Sequence(Value("float32"), length) for
// lists (length -1 when variable), Array2D(shape, "float32") for matrices,
// Sequence(Value("string")) for string lists. `datasets` takes a feature from
// it only where the feature's Arrow field equals the file's (as restored
// from ARROW:schema); elsewhere it infers one from the Arrow type.
std::string huggingfaceFeatures(const ParquetSchema& schema);

}  // namespace egotwin::replay
