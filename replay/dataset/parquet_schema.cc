// The Parquet schema and the features HF `datasets` reads back from it.
#include <nlohmann/json.hpp>

#include <stdexcept>

#include "replay/dataset/parquet_writer.h"

namespace egotwin::replay {

const char* toString(ParquetType type) {
  switch (type) {
    case ParquetType::kInt64: return "int64";
    case ParquetType::kInt32: return "int32";
    case ParquetType::kFloat32: return "float32";
    case ParquetType::kFloat64: return "float64";
    case ParquetType::kBool: return "bool";
    case ParquetType::kString: return "string";
    case ParquetType::kFloat32List: return "list<float32>";
    case ParquetType::kStringList: return "list<string>";
    case ParquetType::kFloat64List: return "list<float64>";
    case ParquetType::kInt64List: return "list<int64>";
  }
  return "?";
}

ParquetSchema& ParquetSchema::addColumn(const std::string& name, ParquetType type) {
  if (name.empty()) throw std::invalid_argument("parquet schema: a column needs a name");
  for (const auto& c : columns_)
    if (c.name == name) throw std::invalid_argument("parquet schema: column '" + name + "' is there already");
  ParquetColumn column;
  column.name = name;
  column.type = type;
  columns_.push_back(std::move(column));
  return *this;
}

ParquetSchema& ParquetSchema::addFloat32Matrix(const std::string& name, int rows, int cols) {
  if (rows <= 0 || cols <= 0)
    throw std::invalid_argument("parquet matrix column '" + name + "': rows and columns must be positive");
  addFloat32List(name, rows * cols);
  columns_.back().matrix_rows = rows;
  return *this;
}

ParquetSchema& ParquetSchema::addFloat32List(const std::string& name, int length) {
  if (length < 0)
    throw std::invalid_argument("parquet schema: list column '" + name + "' has length " +
                                std::to_string(length) + ", expected >= 0 (0: any)");
  addColumn(name, ParquetType::kFloat32List);
  columns_.back().list_length = length;
  return *this;
}

ParquetSchema& ParquetSchema::addList(const std::string& name, ParquetType element, std::vector<int> dims) {
  for (int d : dims)
    if (d <= 0) throw std::invalid_argument("parquet list column '" + name + "': nested sizes must be positive");
  switch (element) {
    case ParquetType::kFloat64: addColumn(name, ParquetType::kFloat64List); break;
    case ParquetType::kInt64: addColumn(name, ParquetType::kInt64List); break;
    case ParquetType::kString:
      if (!dims.empty()) throw std::invalid_argument("parquet list column '" + name + "': strings are listed flat");
      return addColumn(name, ParquetType::kStringList);
    default:
      throw std::invalid_argument("parquet list column '" + name + "': lists of " + toString(element) +
                                  " are not written (float32: addFloat32List)");
  }
  columns_.back().dims = std::move(dims);
  return *this;
}

std::size_t ParquetSchema::indexOf(const std::string& name) const {
  std::string names;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == name) return i;
    names += (i ? ", " : "") + columns_[i].name;
  }
  throw std::out_of_range("parquet schema: no column '" + name + "'; the columns are " +
                          (names.empty() ? "none" : names));
}

std::string huggingfaceFeatures(const ParquetSchema& schema) {
  nlohmann::ordered_json features = nlohmann::ordered_json::object();
  for (const auto& c : schema.columns()) {
    if (c.type == ParquetType::kFloat32List && c.matrix_rows > 0) {
      features[c.name] = {
          {"shape", {c.matrix_rows, c.list_length / c.matrix_rows}}, {"dtype", "float32"}, {"_type", "Array2D"}};
    } else if (c.type == ParquetType::kFloat32List) {
      nlohmann::ordered_json value = {{"dtype", "float32"}, {"_type", "Value"}};
      features[c.name] = {
          {"feature", value}, {"length", c.list_length > 0 ? c.list_length : -1}, {"_type", "Sequence"}};
    } else if (c.type == ParquetType::kStringList) {
      nlohmann::ordered_json value = {{"dtype", "string"}, {"_type", "Value"}};
      features[c.name] = {{"feature", value}, {"length", -1}, {"_type", "Sequence"}};
    } else if (c.type == ParquetType::kFloat64List || c.type == ParquetType::kInt64List) {
      // Sequences of sequences, innermost last, each of its fixed length.
      nlohmann::ordered_json f = {{"dtype", c.type == ParquetType::kFloat64List ? "float64" : "int64"},
                                  {"_type", "Value"}};
      if (c.dims.empty()) f = {{"feature", f}, {"length", -1}, {"_type", "Sequence"}};
      for (auto d = c.dims.rbegin(); d != c.dims.rend(); ++d) f = {{"feature", f}, {"length", *d}, {"_type", "Sequence"}};
      features[c.name] = f;
    } else {
      features[c.name] = {{"dtype", toString(c.type)}, {"_type", "Value"}};
    }
  }
  return nlohmann::ordered_json{{"info", {{"features", features}}}}.dump();
}

}  // namespace egotwin::replay
