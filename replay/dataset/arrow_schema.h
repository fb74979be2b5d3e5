// The Arrow schema of a Parquet file we write, as the `ARROW:schema`
// key-value entry pyarrow reads back: without it pyarrow (and so HF
// `datasets`) sees only the Parquet types, where a fixed-length list is a
// plain list and an Array2D plain nested lists (docs/parquet.md).
//
// Ports: in  a ParquetSchema;
//        out base64 of one IPC-framed Schema message (Arrow columnar format,
//            "Encapsulated message format"; Message.fbs, Schema.fbs), a
//            flatbuffer encoded here by hand.
// Called by ParquetWriter::close(); read back by pyarrow in the tests.
#pragma once

#include <string>
#include <utility>
#include <vector>
#include <string_view>

#include "replay/dataset/parquet_writer.h"

namespace egotwin::replay {

// The IPC bytes: 0xFFFFFFFF, the flatbuffer's padded length (int32 LE), the
// flatbuffer Message{version V5, header Schema}, zero padding to 8 bytes.
// Per column, nullable, the type pyarrow gives what HF `datasets` declares:
//   kInt64/kInt32 int64/int32, kFloat32/kFloat64 float/double, kBool bool,
//   kString utf8, kStringList list<utf8>,
//   kFloat32List fixed_size_list<float>[length] (list<float> for length 0),
//   a matrix list<list<float>> tagged as HF's Array2D extension type.
// `metadata` goes into the Schema's custom_metadata, where pyarrow keeps a
// table's key-value metadata (readers that find ARROW:schema take a file's
// metadata from there: pandas' index, HF's features).
std::string arrowSchemaMessage(const ParquetSchema& schema,
                               const std::vector<std::pair<std::string, std::string>>& metadata = {});

// arrowSchemaMessage() in standard base64 with padding, the form pyarrow
// writes and reads under the `ARROW:schema` key.
std::string arrowSchemaMetadata(const ParquetSchema& schema,
                                const std::vector<std::pair<std::string, std::string>>& metadata = {});


}  // namespace egotwin::replay
