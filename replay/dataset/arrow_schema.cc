// An Arrow IPC Schema message, encoded by hand from the Arrow format's
// flatbuffer definitions (format/Message.fbs, format/Schema.fbs; field slots
// and union ids cited below) and the flatbuffers binary layout: a table is a
// signed offset to its vtable (uint16 vtable bytes, uint16 table bytes, a
// uint16 offset per field slot, 0 for absent), then its fields; strings,
// vectors and sub-tables sit behind uint32 offsets counted from the offset's
// own position, always forward.
#include "replay/dataset/arrow_schema.h"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "twin/base64.h"

namespace egotwin::replay {

namespace {

struct Node;
using NodePtr = std::shared_ptr<const Node>;

// A flatbuffer object before layout: a table, a string or a vector of
// tables or strings.
struct Node {
  struct Field {
    int slot = 0;
    int size = 0;            // scalar bytes; 0 for a reference
    std::uint64_t bits = 0;  // scalar value
    NodePtr ref;
  };
  enum Kind { kTable, kString, kVector } kind = kTable;
  std::vector<Field> fields;  // kTable
  std::string text;           // kString
  std::vector<NodePtr> items;  // kVector
};

Node::Field scalar(int slot, int size, std::uint64_t bits) { return {slot, size, bits, nullptr}; }
Node::Field ref(int slot, NodePtr node) { return {slot, 0, 0, std::move(node)}; }

NodePtr table(std::vector<Node::Field> fields) {
  auto n = std::make_shared<Node>();
  n->fields = std::move(fields);
  return n;
}
NodePtr string(std::string text) {
  auto n = std::make_shared<Node>();
  n->kind = Node::kString;
  n->text = std::move(text);
  return n;
}
NodePtr vector(std::vector<NodePtr> items) {
  auto n = std::make_shared<Node>();
  n->kind = Node::kVector;
  n->items = std::move(items);
  return n;
}

// Lays objects out front to back, each after whatever refers to it, every
// scalar aligned to its size (the flatbuffers verifier pyarrow runs checks it).
class Layout {
 public:
  std::string finish(const NodePtr& root) {
    buf_.assign(4, '\0');  // the root offset
    patch(0, write(*root));
    return buf_;
  }

 private:
  void pad(std::size_t align) {
    while (buf_.size() % align != 0) buf_.push_back('\0');
  }
  void put(std::size_t at, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) buf_[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
  }
  void append(std::uint64_t v, int bytes) {
    buf_.append(static_cast<std::size_t>(bytes), '\0');
    put(buf_.size() - bytes, v, bytes);
  }
  // A uint32 offset at `at` to the object at `target` (after it).
  void patch(std::size_t at, std::size_t target) { put(at, target - at, 4); }

  std::size_t write(const Node& n) {
    switch (n.kind) {
      case Node::kString: {
        pad(4);
        const std::size_t at = buf_.size();
        append(n.text.size(), 4);
        buf_ += n.text;
        buf_.push_back('\0');
        return at;
      }
      case Node::kVector: {
        pad(4);
        const std::size_t at = buf_.size();
        append(n.items.size(), 4);
        buf_.append(4 * n.items.size(), '\0');
        for (std::size_t i = 0; i < n.items.size(); ++i) patch(at + 4 + 4 * i, write(*n.items[i]));
        return at;
      }
      case Node::kTable: break;
    }
    int slots = 0;
    for (const auto& f : n.fields) slots = std::max(slots, f.slot + 1);
    pad(2);
    const std::size_t vtable = buf_.size();
    buf_.append(4 + 2 * static_cast<std::size_t>(slots), '\0');
    pad(4);
    const std::size_t at = buf_.size();
    append(at - vtable, 4);  // soffset: the vtable sits this far before the table
    std::vector<std::size_t> where(n.fields.size());
    for (std::size_t i = 0; i < n.fields.size(); ++i) {
      const auto& f = n.fields[i];
      const int bytes = f.ref ? 4 : f.size;
      pad(static_cast<std::size_t>(bytes));
      where[i] = buf_.size();
      append(f.ref ? 0 : f.bits, bytes);
      put(vtable + 4 + 2 * static_cast<std::size_t>(f.slot), where[i] - at, 2);
    }
    put(vtable, 4 + 2 * static_cast<std::uint64_t>(slots), 2);
    put(vtable + 2, buf_.size() - at, 2);
    for (std::size_t i = 0; i < n.fields.size(); ++i)
      if (n.fields[i].ref) patch(where[i], write(*n.fields[i].ref));
    return at;
  }

  std::string buf_;
};

// Schema.fbs: union Type ids.
constexpr std::uint64_t kInt = 2, kFloatingPoint = 3, kUtf8 = 5, kBool = 6, kList = 12, kFixedSizeList = 16;
// Schema.fbs: enum Precision : short { HALF, SINGLE, DOUBLE }.
constexpr std::uint64_t kSingle = 1, kDouble = 2;

NodePtr keyValue(const std::string& key, const std::string& value) {
  return table({ref(0, string(key)), ref(1, string(value))});  // KeyValue { key; value }
}

// Schema.fbs: table Field { name 0, nullable 1, type_type 2, type 3,
// dictionary 4, children 5, custom_metadata 6 }. Every field nullable, as
// pyarrow makes the fields of a table it builds from Python values; Arrow
// requires the children vector even when empty.
NodePtr field(const std::string& name, std::uint64_t type_id, NodePtr type, std::vector<NodePtr> children = {},
              std::vector<NodePtr> metadata = {}) {
  std::vector<Node::Field> f = {ref(0, string(name)), scalar(1, 1, 1), scalar(2, 1, type_id), ref(3, std::move(type)),
                                ref(5, vector(std::move(children)))};
  if (!metadata.empty()) f.push_back(ref(6, vector(std::move(metadata))));
  return table(std::move(f));
}

NodePtr float32Field(const std::string& name) {
  return field(name, kFloatingPoint, table({scalar(0, 2, kSingle)}));  // FloatingPoint { precision }
}
NodePtr listField(const std::string& name, NodePtr element, std::vector<NodePtr> metadata = {}) {
  return field(name, kList, table({}), {std::move(element)}, std::move(metadata));
}

NodePtr columnField(const ParquetColumn& c) {
  switch (c.type) {
    case ParquetType::kInt64:
    case ParquetType::kInt32:  // Int { bitWidth: int, is_signed: bool }
      return field(c.name, kInt, table({scalar(0, 4, c.type == ParquetType::kInt64 ? 64 : 32), scalar(1, 1, 1)}));
    case ParquetType::kFloat32: return float32Field(c.name);
    case ParquetType::kFloat64: return field(c.name, kFloatingPoint, table({scalar(0, 2, kDouble)}));
    case ParquetType::kBool: return field(c.name, kBool, table({}));
    case ParquetType::kString: return field(c.name, kUtf8, table({}));
    case ParquetType::kStringList: return listField(c.name, field("element", kUtf8, table({})));
    case ParquetType::kFloat64List:
    case ParquetType::kInt64List: {
      // Nested lists as pyarrow types nested Python lists: list<...<element>>.
      NodePtr f = c.type == ParquetType::kInt64List
                      ? field("element", kInt, table({scalar(0, 4, 64), scalar(1, 1, 1)}))
                      : field("element", kFloatingPoint, table({scalar(0, 2, kDouble)}));
      const std::size_t depth = c.dims.empty() ? 1 : c.dims.size();
      for (std::size_t level = 0; level < depth; ++level) f = listField(level + 1 == depth ? c.name : "element", f);
      return f;
    }
    case ParquetType::kFloat32List: break;
  }
  if (c.matrix_rows > 0) {
    // HF datasets' Array2D: an Arrow extension type over list<list<float>>,
    // named and parameterised as datasets/features/features.py
    // (_ArrayXDExtensionType, __arrow_ext_serialize__: json of (shape, dtype))
    // writes it; Arrow keeps both in the field's custom_metadata.
    const int cols = c.list_length / c.matrix_rows;
    const std::string shape =
        "[[" + std::to_string(c.matrix_rows) + ", " + std::to_string(cols) + "], \"float32\"]";
    return listField(c.name, listField("element", float32Field("element")),
                     {keyValue("ARROW:extension:name", "datasets.features.features.Array2DExtensionType"),
                      keyValue("ARROW:extension:metadata", shape)});
  }
  if (c.list_length > 0)  // FixedSizeList { listSize: int }
    return field(c.name, kFixedSizeList, table({scalar(0, 4, static_cast<std::uint64_t>(c.list_length))}),
                 {float32Field("element")});
  return listField(c.name, float32Field("element"));
}

}  // namespace

std::string arrowSchemaMessage(const ParquetSchema& schema,
                               const std::vector<std::pair<std::string, std::string>>& metadata) {
  std::vector<NodePtr> fields;
  for (const auto& c : schema.columns()) fields.push_back(columnField(c));
  // Schema { endianness 0 (Little, the default), fields 1, custom_metadata 2 }.
  std::vector<Node::Field> members = {ref(1, vector(std::move(fields)))};
  if (!metadata.empty()) {
    std::vector<NodePtr> pairs;
    for (const auto& [key, value] : metadata) pairs.push_back(keyValue(key, value));
    members.push_back(ref(2, vector(std::move(pairs))));
  }
  const NodePtr schema_table = table(std::move(members));
  // Message.fbs: Message { version 0 (MetadataVersion V5 = 4), header_type 1
  // (MessageHeader Schema = 1), header 2, bodyLength 3 (0, the default) }.
  const NodePtr message = table({scalar(0, 2, 4), scalar(1, 1, 1), ref(2, schema_table)});
  std::string flatbuffer = Layout().finish(message);
  while (flatbuffer.size() % 8 != 0) flatbuffer.push_back('\0');
  std::string out = "\xFF\xFF\xFF\xFF";  // continuation marker
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((flatbuffer.size() >> (8 * i)) & 0xFF));
  return out + flatbuffer;
}

std::string arrowSchemaMetadata(const ParquetSchema& schema,
                                const std::vector<std::pair<std::string, std::string>>& metadata) {
  return twin::base64Encode(arrowSchemaMessage(schema, metadata));
}


}  // namespace egotwin::replay
