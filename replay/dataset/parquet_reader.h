// Reads back the Parquet files ParquetWriter writes, for `egotwin merge`
// (which rewrites the index columns of several exports' data files): the
// same subset of the format, every other encoding, codec or type refused.
//
// Ports: in  a .parquet path;
//        out a ParquetTable: the schema, the columns' values and the
//            key-value metadata, which ParquetWriter writes again (the same
//            bytes for a file of ours written with the default page size).
// Called by the merge; the tests read files of ours and of pyarrow.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "replay/dataset/parquet_writer.h"

namespace egotwin::replay {

struct ParquetTable {
  ParquetSchema schema;
  // columns[c][r]: row r of column c, the alternative ParquetWriter takes.
  std::vector<std::vector<ParquetValue>> columns;
  // The key-value metadata in file order, less ARROW:schema (the writer
  // makes its own from the schema).
  std::vector<std::pair<std::string, std::string>> metadata;
  std::string created_by;
  std::vector<std::size_t> row_group_rows;  // rows per row group, in order

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  std::vector<ParquetValue> row(std::size_t r) const;
  // Options that write the table as it was read: its metadata, created_by,
  // and row groups of the first group's size (the writer's only pattern).
  ParquetWriteOptions writeOptions() const;
};

// Reads the whole file. Accepted: format version 1 or 2 footers; columns
// REQUIRED or OPTIONAL without nulls: INT64, INT32, FLOAT, DOUBLE, BOOLEAN,
// BYTE_ARRAY as STRING, three-level LISTs of FLOAT or STRING (empty lists
// too), a LIST of LISTs of FLOAT declared as an Array2D in the "huggingface"
// key; data pages v1, PLAIN values, RLE/bit-packed levels, UNCOMPRESSED.
// A fixed list length (and a matrix's shape) comes from the "huggingface"
// key and is checked on every row. Anything else (dictionary pages, data
// pages v2, a codec, another encoding or type, a null) throws
// std::runtime_error naming the file and the column.
ParquetTable readParquet(const std::string& path);

}  // namespace egotwin::replay
