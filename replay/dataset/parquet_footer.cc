// The footer of a Parquet file: FileMetaData in Thrift's compact protocol
// (parquet.thrift field ids in the calls below).
#include <limits>

#include "replay/dataset/arrow_schema.h"
#include "replay/dataset/parquet_format.h"

namespace egotwin::replay::parquet {

namespace {

// The leaf's type, repetition and name; a string gets both annotations.
void writeLeaf(CompactWriter& t, std::int32_t physical_type, const std::string& name) {
  t.i32Field(1, physical_type);
  t.i32Field(3, kOptional);
  t.binaryField(4, name);
  if (physical_type == kTypeByteArray) {
    t.i32Field(6, kConvertedUtf8);
    t.structField(10);
    t.structField(kLogicalString);
    t.endStruct();
    t.endStruct();
  }
}

// SchemaElement list: the root, then per column its element (lists: an
// `optional group <name> (LIST) { repeated group list { ... } }` per level).
void writeSchema(CompactWriter& t, const ParquetSchema& schema) {
  std::size_t schema_elements = 1;
  for (const auto& c : schema.columns()) schema_elements += 1 + 2 * listDepth(c);
  t.listField(2, CompactWriter::kStruct, schema_elements);
  t.beginStruct();  // the root
  t.binaryField(4, "schema");
  t.i32Field(5, static_cast<std::int32_t>(schema.size()));
  t.endStruct();
  for (const auto& c : schema.columns()) {
    t.beginStruct();
    if (listDepth(c) > 0) {
      // Per level `optional group <name> (LIST) { repeated group list { ... } }`;
      // an inner level's group is its outer level's element.
      for (int level = 0; level < listDepth(c); ++level) {
        t.i32Field(3, kOptional);
        t.binaryField(4, level == 0 ? c.name : "element");
        t.i32Field(5, 1);
        t.i32Field(6, kConvertedList);
        t.structField(10);
        t.structField(kLogicalList);
        t.endStruct();
        t.endStruct();
        t.endStruct();
        t.beginStruct();
        t.i32Field(3, kRepeated);
        t.binaryField(4, "list");
        t.i32Field(5, 1);
        t.endStruct();
        t.beginStruct();
      }
      writeLeaf(t, physicalType(c.type), "element");
    } else {
      writeLeaf(t, physicalType(c.type), c.name);
    }
    t.endStruct();
  }
}

// One ColumnChunk with its ColumnMetaData and Statistics.
void writeColumnChunk(CompactWriter& t, const ColumnChunkRecord& chunk, const ParquetColumn& column) {
  t.beginStruct();  // ColumnChunk
  t.i64Field(2, static_cast<std::int64_t>(chunk.data_page_offset));
  t.structField(3);  // ColumnMetaData
  t.i32Field(1, physicalType(column.type));
  t.listField(2, CompactWriter::kI32, 2);  // values PLAIN, levels RLE
  t.i32Element(kEncodingPlain);
  t.i32Element(kEncodingRle);
  const int depth = listDepth(column);
  t.listField(3, CompactWriter::kBinary, 1 + 2 * depth);
  t.binaryElement(column.name);
  for (int level = 0; level < depth; ++level) {
    t.binaryElement("list");
    t.binaryElement("element");
  }
  t.i32Field(4, kCodecUncompressed);
  t.i64Field(5, static_cast<std::int64_t>(chunk.num_values));
  t.i64Field(6, static_cast<std::int64_t>(chunk.size));
  t.i64Field(7, static_cast<std::int64_t>(chunk.size));
  t.i64Field(9, static_cast<std::int64_t>(chunk.data_page_offset));
  if (chunk.has_null_count || chunk.has_min_max) {
    t.structField(12);  // Statistics
    if (chunk.has_null_count) t.i64Field(3, 0);
    if (chunk.has_min_max) {
      t.binaryField(5, chunk.max_value);
      t.binaryField(6, chunk.min_value);
    }
    t.endStruct();
  }
  t.endStruct();
  t.endStruct();
}

// RowGroup number g.
void writeRowGroup(CompactWriter& t, const RowGroupRecord& group, std::size_t g, const ParquetSchema& schema) {
  t.beginStruct();
  t.listField(1, CompactWriter::kStruct, group.columns.size());
  for (std::size_t c = 0; c < group.columns.size(); ++c) writeColumnChunk(t, group.columns[c], schema.columns()[c]);
  t.i64Field(2, static_cast<std::int64_t>(group.size));  // total_byte_size (uncompressed)
  t.i64Field(3, static_cast<std::int64_t>(group.num_rows));
  t.i64Field(5, static_cast<std::int64_t>(group.file_offset));
  t.i64Field(6, static_cast<std::int64_t>(group.size));  // total_compressed_size
  if (g <= static_cast<std::size_t>(std::numeric_limits<std::int16_t>::max()))
    t.i16Field(7, static_cast<std::int16_t>(g));
  t.endStruct();
}

}  // namespace

std::string fileMetaData(const ParquetSchema& schema, const std::vector<RowGroupRecord>& row_groups,
                         std::uint64_t rows, const ParquetWriteOptions& options) {
  CompactWriter t;  // FileMetaData
  t.beginStruct();
  t.i32Field(1, 1);  // format version 1: data pages v1, as parquet-mr writes
  writeSchema(t, schema);
  t.i64Field(3, static_cast<std::int64_t>(rows));
  t.listField(4, CompactWriter::kStruct, row_groups.size());
  for (std::size_t g = 0; g < row_groups.size(); ++g) writeRowGroup(t, row_groups[g], g, schema);
  // ARROW:schema first, as pyarrow puts it; then the caller's entries.
  std::vector<std::pair<std::string, std::string>> metadata = {
      {"ARROW:schema", arrowSchemaMetadata(schema, options.metadata)}};
  metadata.insert(metadata.end(), options.metadata.begin(), options.metadata.end());
  {
    t.listField(5, CompactWriter::kStruct, metadata.size());
    for (const auto& [key, value] : metadata) {
      t.beginStruct();
      t.binaryField(1, key);
      t.binaryField(2, value);
      t.endStruct();
    }
  }
  t.binaryField(6, options.created_by);
  // One ColumnOrder per leaf, each TYPE_ORDER: min/max above follow the
  // type-defined order.
  t.listField(7, CompactWriter::kStruct, schema.size());
  for (std::size_t c = 0; c < schema.size(); ++c) {
    t.beginStruct();
    t.structField(1);
    t.endStruct();
    t.endStruct();
  }
  t.endStruct();
  return t.bytes();
}

}  // namespace egotwin::replay::parquet
