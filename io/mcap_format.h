// MCAP facts shared by the reader and the writer (the MCAP specification, major version 0).
// A file is <magic><Header>[data records]<DataEnd>[summary records][summary offsets]<Footer>
// <magic>; every record is <opcode u8><content length u64><content>, integers
// little-endian, a string or byte array is prefixed with its u32 length (a chunk's records
// with u64), a map with its u32 length in bytes. Messages are written alone or inside Chunk
// records, whose records may be compressed (lz4 frame, zstd, or "" for none) and carry the
// CRC-32 of their uncompressed bytes (0: not computed).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace ealio::io::mcap {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr size_t kMagicSize = 8;
constexpr size_t kFooterRecordSize = 1 + 8 + 20;  // opcode, length, three fields

enum Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Writes records' fields little-endian into a byte buffer.
class Bytes {
 public:
  template <typename T>
  void Put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);  // the host is little-endian
    b_.insert(b_.end(), p, p + sizeof(T));
  }
  void PutString(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
  }
  void PutRaw(const std::vector<std::uint8_t>& v) { b_.insert(b_.end(), v.begin(), v.end()); }
  std::vector<std::uint8_t>& data() { return b_; }

 private:
  std::vector<std::uint8_t> b_;
};

// A whole record: opcode, length, content.
inline std::vector<std::uint8_t> Record(Op op, const std::vector<std::uint8_t>& content) {
  Bytes r;
  r.Put(static_cast<std::uint8_t>(op));
  r.Put(static_cast<std::uint64_t>(content.size()));
  r.PutRaw(content);
  return std::move(r.data());
}

}  // namespace ealio::io::mcap
