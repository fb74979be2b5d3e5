// What the MCAP reader (mcap_reader.h) and writer (replay/report/mcap_writer.h)
// share: the magic at both ends of a file and the record opcodes
// (https://mcap.dev/spec, format version 0, "Records").
#pragma once

#include <cstdint>

namespace egotwin::replay::mcap {

inline constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes (the array holds a trailing NUL)
inline constexpr int kMagicBytes = 8;

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

}  // namespace egotwin::replay::mcap
