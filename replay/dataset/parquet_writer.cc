#include "replay/dataset/parquet_writer.h"

#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include "replay/dataset/parquet_format.h"

namespace fs = std::filesystem;

namespace egotwin::replay {

using parquet::alternativeOf;
using parquet::appendLittleEndian;
using parquet::ChunkStatistics;
using parquet::ColumnChunkRecord;
using parquet::CompactWriter;
using parquet::doubleBits;
using parquet::encodeLevels;
using parquet::fileMetaData;
using parquet::floatBits;
using parquet::isUtf8;
using parquet::kEncodingPlain;
using parquet::kEncodingRle;
using parquet::kMagic;
using parquet::kPageData;
using parquet::RowGroupRecord;
using parquet::setMinMax;

// One column's pages of the row group being filled.
struct ParquetWriter::ColumnBuffer {
  ParquetColumn column;
  // The page being filled.
  std::string values;                  // PLAIN-encoded
  std::vector<std::uint8_t> rep, def;  // lists: a level pair per value, one per empty list
  std::size_t page_values = 0;         // level pairs
  std::size_t page_rows = 0;
  int bool_bits = 0;  // bits used in values' last byte (kBool)
  // The row group's finished pages, header and data each.
  std::vector<std::string> pages;
  std::size_t chunk_values = 0;
  ChunkStatistics statistics;

  bool isList() const { return parquet::isList(column.type); }

  void appendString(const std::string& v) {
    appendLittleEndian(values, v.size(), 4);
    values += v;
    statistics.addString(v);
  }

  // A list's values: repetition 0 starts the row; in a matrix 1 starts an
  // inner list and 2 continues one, in a flat list 1 continues it. Every
  // value is present (the maximum definition level); an empty list is one
  // level pair, definition 1 (the list there, no element).
  template <typename T, typename AppendValue>
  void appendList(const std::vector<T>& v, AppendValue appendValue) {
    const auto present = static_cast<std::uint8_t>(parquet::maxDefinitionLevel(column));
    if (v.empty()) {
      rep.push_back(0);
      def.push_back(1);
      ++page_values;
    }
    const std::size_t cols = column.matrix_rows > 0 ? v.size() / column.matrix_rows : 0;
    // Nested dims: value i repeats at the outermost level whose list it
    // starts, level L starting a list where i is a multiple of the sizes
    // inside it.
    std::vector<std::size_t> inner;  // inner[L - 1]: values in a list of level L
    for (std::size_t level = 1; level <= column.dims.size(); ++level) {
      std::size_t n = 1;
      for (std::size_t d = level; d < column.dims.size(); ++d) n *= static_cast<std::size_t>(column.dims[d]);
      inner.push_back(n);
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!inner.empty()) {
        std::uint8_t level = 0;
        if (i > 0) {
          level = static_cast<std::uint8_t>(inner.size());
          for (std::size_t L = 1; L <= inner.size(); ++L)
            if (i % inner[L - 1] == 0) {
              level = static_cast<std::uint8_t>(L);
              break;
            }
        }
        rep.push_back(level);
      } else if (cols > 0) {
        rep.push_back(i == 0 ? 0 : (i % cols == 0 ? 1 : 2));
      } else {
        rep.push_back(i == 0 ? 0 : 1);
      }
      def.push_back(present);
      appendValue(v[i]);
    }
    page_values += v.size();
    ++page_rows;
  }

  void append(const ParquetValue& value) {
    switch (column.type) {
      case ParquetType::kInt64: {
        const auto v = std::get<std::int64_t>(value);
        appendLittleEndian(values, static_cast<std::uint64_t>(v), 8);
        statistics.addInt(v);
        break;
      }
      case ParquetType::kInt32: {
        const auto v = std::get<std::int32_t>(value);
        appendLittleEndian(values, static_cast<std::uint32_t>(v), 4);
        statistics.addInt(v);
        break;
      }
      case ParquetType::kFloat32: {
        const float v = std::get<float>(value);
        appendLittleEndian(values, floatBits(v), 4);
        statistics.addFloat(v);
        break;
      }
      case ParquetType::kFloat64: {
        const double v = std::get<double>(value);
        appendLittleEndian(values, doubleBits(v), 8);
        statistics.addFloat(v);
        break;
      }
      case ParquetType::kBool: {
        const bool v = std::get<bool>(value);
        if (bool_bits == 0) values.push_back(0);
        if (v) values.back() = static_cast<char>(values.back() | (1 << bool_bits));
        bool_bits = (bool_bits + 1) % 8;
        statistics.addInt(v ? 1 : 0);
        break;
      }
      case ParquetType::kString: appendString(std::get<std::string>(value)); break;
      case ParquetType::kFloat32List:
        appendList(std::get<std::vector<float>>(value), [this](float v) {
          appendLittleEndian(values, floatBits(v), 4);
          statistics.addFloat(v);
        });
        return;
      case ParquetType::kStringList:
        appendList(std::get<std::vector<std::string>>(value), [this](const std::string& v) { appendString(v); });
        return;
      case ParquetType::kFloat64List:
        appendList(std::get<std::vector<double>>(value), [this](double v) {
          appendLittleEndian(values, doubleBits(v), 8);
          statistics.addFloat(v);
        });
        return;
      case ParquetType::kInt64List:
        appendList(std::get<std::vector<std::int64_t>>(value), [this](std::int64_t v) {
          appendLittleEndian(values, static_cast<std::uint64_t>(v), 8);
          statistics.addInt(v);
        });
        return;
    }
    ++page_values;  // a flat value, present: definition level 1, written as one run
    ++page_rows;
  }

  // Closes the page being filled (data page v1: repetition levels, definition
  // levels, values), when it holds a row.
  void finishPage() {
    if (page_rows == 0) return;
    std::string data;
    if (isList())
      data = encodeLevels(rep) + encodeLevels(def);
    else
      data = encodeLevels(std::vector<std::uint8_t>(page_values, 1));
    data += values;
    if (data.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      throw std::runtime_error("column '" + column.name + "': a data page past 2 GiB");
    CompactWriter header;
    header.beginStruct();
    header.i32Field(1, kPageData);
    header.i32Field(2, static_cast<std::int32_t>(data.size()));  // uncompressed
    header.i32Field(3, static_cast<std::int32_t>(data.size()));  // compressed: the same
    header.structField(5);                                       // DataPageHeader
    header.i32Field(1, static_cast<std::int32_t>(page_values));
    header.i32Field(2, kEncodingPlain);
    header.i32Field(3, kEncodingRle);  // definition levels
    header.i32Field(4, kEncodingRle);  // repetition levels
    header.endStruct();
    header.endStruct();
    pages.push_back(header.bytes() + data);
    chunk_values += page_values;
    values.clear();
    rep.clear();
    def.clear();
    page_values = page_rows = 0;
    bool_bits = 0;
  }
};


ParquetWriter::ParquetWriter(std::string path, ParquetSchema schema, ParquetWriteOptions options)
    : path_(std::move(path)), schema_(std::move(schema)), options_(std::move(options)) {
  if (schema_.size() == 0) throw std::invalid_argument(path_ + ": a parquet schema needs a column");
  std::set<std::string> keys;
  for (const auto& [key, value] : options_.metadata)
    if (key == "ARROW:schema")
      throw std::invalid_argument(path_ + ": parquet metadata key 'ARROW:schema' is the writer's own");
    else if (!keys.insert(key).second)
      throw std::invalid_argument(path_ + ": parquet metadata key '" + key + "' given twice");
  for (const auto& column : schema_.columns()) {
    buffers_.push_back(std::make_unique<ColumnBuffer>());
    buffers_.back()->column = column;
  }
  // The temporary (and the parent folders) only once the options are checked.
  try {
    file_.emplace(path_);
  } catch (const fs::filesystem_error& e) {
    throw std::runtime_error("cannot write " + path_ + ": " + e.code().message());
  }
  out_.open(file_->temporaryPath(), std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + file_->temporaryPath());
  writeBytes(kMagic);
}

ParquetWriter::~ParquetWriter() {
  if (closed_) return;
  out_.close();
  if (file_) file_->discard();
}

void ParquetWriter::writeBytes(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) fail("write failed");
  offset_ += bytes.size();
}

void ParquetWriter::fail(const std::string& what) {
  closed_ = true;
  out_.close();
  file_->discard();
  throw std::runtime_error(path_ + ": " + what);
}

void ParquetWriter::appendRow(const std::vector<ParquetValue>& row) {
  if (closed_) throw std::logic_error(path_ + ": parquet writer already closed");
  const auto& columns = schema_.columns();
  const std::string where = path_ + ": row " + std::to_string(rows_);
  if (row.size() != columns.size())
    throw std::invalid_argument(where + ": " + std::to_string(row.size()) + " values, expected " +
                                std::to_string(columns.size()));
  // Everything is checked before anything is appended.
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const auto& column = columns[c];
    const std::string what = where + ", column '" + column.name + "' (" + toString(column.type) + ")";
    if (row[c].index() != alternativeOf(column.type))
      throw std::invalid_argument(what + ": got a " + toString(static_cast<ParquetType>(row[c].index())) +
                                  " value");
    if (column.type == ParquetType::kFloat32List && column.list_length > 0) {
      const auto n = std::get<std::vector<float>>(row[c]).size();
      if (n != static_cast<std::size_t>(column.list_length))
        throw std::invalid_argument(what + ": " + std::to_string(n) + " values, expected " +
                                    std::to_string(column.list_length));
    }
    if (!column.dims.empty()) {
      std::size_t want = 1;
      for (int d : column.dims) want *= static_cast<std::size_t>(d);
      const std::size_t n = column.type == ParquetType::kFloat64List ? std::get<std::vector<double>>(row[c]).size()
                                                                      : std::get<std::vector<std::int64_t>>(row[c]).size();
      if (n != want)
        throw std::invalid_argument(what + ": " + std::to_string(n) + " values, expected " + std::to_string(want));
    }
    if (column.type == ParquetType::kString && !isUtf8(std::get<std::string>(row[c])))
      throw std::invalid_argument(what + ": not UTF-8");
    if (column.type == ParquetType::kStringList) {
      const auto& list = std::get<std::vector<std::string>>(row[c]);
      for (std::size_t i = 0; i < list.size(); ++i)
        if (!isUtf8(list[i])) throw std::invalid_argument(what + ": element " + std::to_string(i) + " not UTF-8");
    }
  }
  for (std::size_t c = 0; c < columns.size(); ++c) {
    auto& buffer = *buffers_[c];
    buffer.append(row[c]);
    if (buffer.values.size() >= options_.page_bytes) buffer.finishPage();
  }
  ++rows_;
  ++group_rows_;
  if (options_.row_group_rows > 0 && group_rows_ >= options_.row_group_rows) flushRowGroup();
}

void ParquetWriter::flushRowGroup() {
  if (group_rows_ == 0) return;
  RowGroupRecord group;
  group.num_rows = group_rows_;
  group.file_offset = offset_;
  for (auto& buffer : buffers_) {
    try {
      buffer->finishPage();
    } catch (const std::runtime_error& e) {
      fail(e.what());
    }
    ColumnChunkRecord chunk;
    chunk.data_page_offset = offset_;
    for (const auto& page : buffer->pages) writeBytes(page);
    chunk.size = offset_ - chunk.data_page_offset;
    chunk.num_values = buffer->chunk_values;
    // A list's element column has no nulls either, but readers disagree on
    // whether an empty list counts as one: say nothing for lists.
    chunk.has_null_count = !buffer->isList();
    setMinMax(chunk, buffer->column.type, buffer->statistics);
    group.size += chunk.size;
    group.columns.push_back(std::move(chunk));
    buffer->pages.clear();
    buffer->chunk_values = 0;
    buffer->statistics.clear();
  }
  row_groups_.push_back(std::move(group));
  group_rows_ = 0;
}

void ParquetWriter::close() {
  if (closed_) throw std::logic_error(path_ + ": parquet writer already closed");
  flushRowGroup();
  const std::string metadata = fileMetaData(schema_, row_groups_, rows_, options_);
  std::string footer = metadata;
  appendLittleEndian(footer, metadata.size(), 4);
  footer += kMagic;
  writeBytes(footer);
  out_.close();
  if (!out_) fail("write failed");
  try {
    file_->commit();  // removes the temporary when the rename fails
  } catch (const std::runtime_error& e) {
    closed_ = true;
    throw std::runtime_error(path_ + ": " + e.what());
  }
  closed_ = true;
}

}  // namespace egotwin::replay
