#include "io/bag_format.h"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>
#include <tuple>

#include "io/io_error.h"

namespace ealio::io {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr size_t kMagicSize = sizeof(kMagic) - 1;
constexpr std::uint32_t kMaxHeader = 1u << 26;  // no real record header comes near this
constexpr std::uint8_t kOpMessage = 0x02, kOpBagHeader = 0x03, kOpIndex = 0x04, kOpChunk = 0x05,
                       kOpChunkInfo = 0x06, kOpConnection = 0x07;

using Fields = std::map<std::string, std::string>;

std::string At(const std::string& path, std::uint64_t offset) {
  return "bag '" + path + "' at byte " + std::to_string(offset);
}

template <typename T>
T Le(const void* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // the bag format and the host are little-endian
  return v;
}

template <typename T>
T FieldAs(const Fields& f, const char* name, const std::string& where) {
  const auto it = f.find(name);
  if (it == f.end() || it->second.size() != sizeof(T)) {
    throw IoError(IoErrorCode::kCorrupt, where + ": record field '" + name + "' missing or bad");
  }
  return Le<T>(it->second.data());
}

std::uint64_t TimeNs(const Fields& f, const std::string& where) {
  const std::uint64_t t = FieldAs<std::uint64_t>(f, "time", where);
  return (t & 0xffffffffu) * 1000000000ull + (t >> 32);  // sec u32 then nsec u32
}

// Parses "len name=value" fields; returns false if they do not tile the buffer exactly.
bool ParseFields(const std::uint8_t* p, std::uint32_t n, Fields* out) {
  out->clear();
  std::uint32_t pos = 0;
  while (pos < n) {
    if (n - pos < 4) return false;
    const std::uint32_t len = Le<std::uint32_t>(p + pos);
    pos += 4;
    if (len > n - pos) return false;
    const std::string field(reinterpret_cast<const char*>(p + pos), len);
    const auto eq = field.find('=');
    if (eq == std::string::npos) return false;
    (*out)[field.substr(0, eq)] = field.substr(eq + 1);
    pos += len;
  }
  return true;
}

std::uint8_t Op(const Fields& f, const std::string& where) {
  return FieldAs<std::uint8_t>(f, "op", where);
}

std::uint64_t FileSize(std::ifstream& in) {
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  in.seekg(0);
  return size;
}

// One top-level record header, read from the stream. Returns false at a clean end of file;
// throws kTruncated if the file ends inside the record, kCorrupt if the header is garbage.
bool ReadRecordHeader(std::ifstream& in, std::uint64_t file_size, const std::string& path,
                      Fields* fields, std::uint32_t* data_len) {
  const auto offset = static_cast<std::uint64_t>(in.tellg());
  if (offset == file_size) return false;
  const std::string where = At(path, offset);
  if (file_size - offset < 4)
    throw IoError(IoErrorCode::kTruncated, where + ": file ends in a record");
  std::uint8_t len4[4];
  in.read(reinterpret_cast<char*>(len4), 4);
  const std::uint32_t header_len = Le<std::uint32_t>(len4);
  if (header_len > kMaxHeader) throw IoError(IoErrorCode::kCorrupt, where + ": bad record length");
  if (file_size - offset - 4 < header_len + 4ull) {
    throw IoError(IoErrorCode::kTruncated, where + ": file ends inside a record header");
  }
  std::vector<std::uint8_t> header(header_len);
  in.read(reinterpret_cast<char*>(header.data()), header_len);
  in.read(reinterpret_cast<char*>(len4), 4);
  *data_len = Le<std::uint32_t>(len4);
  if (!ParseFields(header.data(), header_len, fields) || fields->count("op") == 0) {
    throw IoError(IoErrorCode::kCorrupt, where + ": record header does not parse");
  }
  if (file_size - offset - 8 - header_len < *data_len) {
    throw IoError(IoErrorCode::kTruncated, where + ": file ends inside a record's data (" +
                                               std::to_string(*data_len) + " bytes announced)");
  }
  return true;
}

std::vector<std::uint8_t> Decompress(const std::string& compression, std::uint32_t size,
                                     std::vector<std::uint8_t>& data, const std::string& where) {
  if (size > kMaxChunkSize) {
    throw IoError(IoErrorCode::kCorrupt,
                  where + ": chunk of " + std::to_string(size) + " bytes, more than a bag has");
  }
  if (compression == "none") {
    if (data.size() != size) throw IoError(IoErrorCode::kCorrupt, where + ": chunk size mismatch");
    return std::move(data);
  }
  if (compression != "bz2" && compression != "lz4") {
    throw IoError(IoErrorCode::kCorrupt,
                  where + ": unknown chunk compression '" + compression + "'");
  }
  // Not zero-filled: a corrupt chunk that announces a large size and fails early costs no
  // memory beyond what it really decompressed.
  const std::unique_ptr<char[]> out(new char[std::max<std::uint32_t>(size, 1)]);
  unsigned int out_size = size;
  char* in = reinterpret_cast<char*>(data.data());
  const auto in_size = static_cast<unsigned int>(data.size());
  const bool ok = compression == "bz2"
                      ? BZ2_bzBuffToBuffDecompress(out.get(), &out_size, in, in_size, 0, 0) == BZ_OK
                      : roslz4_buffToBuffDecompress(in, in_size, out.get(), &out_size) == ROSLZ4_OK;
  if (!ok || out_size != size) {
    throw IoError(IoErrorCode::kCorrupt, where + ": " + compression + " chunk does not decompress");
  }
  return std::vector<std::uint8_t>(out.get(), out.get() + size);
}

// A connection record: `header` holds conn and topic, `data` the type, md5sum and definition.
BagConnection ParseConnection(const Fields& header, const std::vector<std::uint8_t>& data,
                              const std::string& where) {
  Fields conn;
  if (!ParseFields(data.data(), static_cast<std::uint32_t>(data.size()), &conn)) {
    throw IoError(IoErrorCode::kCorrupt, where + ": connection record does not parse");
  }
  BagConnection c;
  c.id = FieldAs<std::uint32_t>(header, "conn", where);
  c.topic = header.count("topic") ? header.at("topic") : conn["topic"];
  c.type = conn["type"];
  c.md5sum = conn["md5sum"];
  c.definition = conn["message_definition"];
  return c;
}

std::vector<std::uint8_t> ReadData(std::ifstream& in, std::uint32_t len) {
  std::vector<std::uint8_t> data(len);
  in.read(reinterpret_cast<char*>(data.data()), len);
  return data;
}

}  // namespace

void CheckBagMagic(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    // A pipe (`--bag <(cat x.bag)`) or a directory: bags are read by seeking to their index.
    throw IoError(IoErrorCode::kFileMissing,
                  "bag '" + path +
                      "' is not a regular file (a directory or a pipe); bags are read by "
                      "seeking, so give the file itself");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(IoErrorCode::kFileMissing, "cannot open bag '" + path + "'");
  char head[kMagicSize] = {};
  in.read(head, kMagicSize);
  const std::string got(head, static_cast<size_t>(in.gcount()));
  if (got.rfind("#ROSBAG V", 0) != 0) {
    throw IoError(IoErrorCode::kNotABag, "'" + path + "' is not a ROS bag (no #ROSBAG header)");
  }
  if (got != kMagic) {
    const std::string version =
        got.substr(9, got.find('\n') == std::string::npos ? std::string::npos : got.find('\n') - 9);
    throw IoError(IoErrorCode::kBadVersion,
                  "bag '" + path + "' has version " + version + "; only 2.0 is supported");
  }
}

BagIndexReader::BagIndexReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  CheckBagMagic(path);
  file_size_ = FileSize(in_);
  in_.seekg(kMagicSize);
  Fields f;
  std::uint32_t data_len = 0;
  std::uint64_t index_pos = 0;
  std::uint32_t chunk_count = 0, chunk_infos = 0;
  bool index_pos_is_a_record = false;
  for (;;) {
    const auto offset = static_cast<std::uint64_t>(in_.tellg());
    if (!ReadRecordHeader(in_, file_size_, path_, &f, &data_len)) break;
    const std::string where = At(path_, offset);
    const auto data_pos = static_cast<std::uint64_t>(in_.tellg());
    index_pos_is_a_record = index_pos_is_a_record || offset == index_pos;
    switch (Op(f, where)) {
      case kOpBagHeader:
        index_pos = FieldAs<std::uint64_t>(f, "index_pos", where);
        chunk_count = FieldAs<std::uint32_t>(f, "chunk_count", where);
        in_.seekg(data_len, std::ios::cur);
        break;
      case kOpChunk:
        chunks_.push_back(Chunk{offset, data_pos, data_len,
                                FieldAs<std::uint32_t>(f, "size", where), f["compression"]});
        if (chunks_.back().size > kMaxChunkSize) {
          throw IoError(IoErrorCode::kCorrupt, where + ": chunk larger than a bag has");
        }
        in_.seekg(data_len, std::ios::cur);
        break;
      case kOpIndex: {
        const auto count = FieldAs<std::uint32_t>(f, "count", where);
        if (chunks_.empty() || FieldAs<std::uint32_t>(f, "ver", where) != 1 ||
            data_len != 12ull * count) {
          throw IoError(IoErrorCode::kCorrupt, where + ": index record does not fit its chunk");
        }
        const auto conn = FieldAs<std::uint32_t>(f, "conn", where);
        const std::vector<std::uint8_t> data = ReadData(in_, data_len);
        const auto chunk = static_cast<std::uint32_t>(chunks_.size() - 1);
        for (std::uint32_t i = 0; i < count; ++i) {
          const std::uint64_t t = Le<std::uint64_t>(data.data() + 12 * i);
          const auto entry_offset = Le<std::uint32_t>(data.data() + 12 * i + 8);
          if (entry_offset >= chunks_.back().size) {
            throw IoError(IoErrorCode::kCorrupt, where + ": index entry outside its chunk");
          }
          entries_.push_back(
              {(t & 0xffffffffu) * 1000000000ull + (t >> 32), chunk, entry_offset, conn});
        }
        break;
      }
      case kOpConnection: {
        BagConnection c = ParseConnection(f, ReadData(in_, data_len), where);
        connections_.emplace(c.id, std::move(c));
        break;
      }
      case kOpChunkInfo:
        ++chunk_infos;
        in_.seekg(data_len, std::ios::cur);
        break;
      default:
        throw IoError(IoErrorCode::kCorrupt, where + ": unexpected record op");
    }
  }
  // A bag closed with no message (rosbag writes one) has no chunk and its index starts, and
  // ends, at the end of the file: complete, and empty.
  const bool empty_bag = chunk_count == 0 && index_pos == file_size_ && chunks_.empty();
  if (!empty_bag && (index_pos == 0 || !index_pos_is_a_record || chunk_infos != chunk_count ||
                     chunks_.size() != chunk_count)) {
    throw IoError(IoErrorCode::kCorrupt, "bag '" + path_ + "' has no complete index");
  }
  for (const IndexEntry& e : entries_) {
    if (!connections_.count(e.conn)) {
      throw IoError(IoErrorCode::kCorrupt, "bag '" + path_ + "': index of connection " +
                                               std::to_string(e.conn) +
                                               ", which the bag does not have");
    }
  }
  std::sort(entries_.begin(), entries_.end(), [](const IndexEntry& a, const IndexEntry& b) {
    return std::tie(a.time_ns, a.chunk, a.offset) < std::tie(b.time_ns, b.chunk, b.offset);
  });
  begin_ns_ = entries_.empty() ? 0 : entries_.front().time_ns;
}

void BagIndexReader::LoadChunk(std::uint32_t chunk) {
  if (has_loaded_ && loaded_ == chunk) return;
  has_loaded_ = false;
  const Chunk& c = chunks_[chunk];
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(c.data_pos));
  std::vector<std::uint8_t> data = ReadData(in_, c.data_len);
  if (!in_) throw IoError(IoErrorCode::kTruncated, At(path_, c.offset) + ": chunk cannot be read");
  chunk_data_ = Decompress(c.compression, c.size, data, At(path_, c.offset));
  loaded_ = chunk;
  has_loaded_ = true;
}

bool BagIndexReader::Next(RawBagMessage* msg) {
  // One damaged chunk or record costs what it holds: it is reported and reading goes on.
  while (next_ < selection_.size()) {
    try {
      if (ReadEntry(selection_[next_], msg)) {
        ++next_;
        return true;
      }
    } catch (const IoError& e) {
      if (e.code() != IoErrorCode::kCorrupt) throw;
      damage_.push_back(e.what());
    }
    ++next_;
  }
  return false;
}

std::vector<std::string> BagIndexReader::TakeDamage() {
  std::vector<std::string> out;
  out.swap(damage_);
  return out;
}

bool BagIndexReader::ReadEntry(const IndexEntry& e, RawBagMessage* msg) {
  if (bad_chunks_.count(e.chunk)) return false;  // reported once, when it failed
  try {
    LoadChunk(e.chunk);
  } catch (const IoError& error) {
    if (error.code() != IoErrorCode::kCorrupt) throw;
    bad_chunks_.insert(e.chunk);
    throw IoError(IoErrorCode::kCorrupt,
                  std::string(error.what()) + "; the messages of this chunk are skipped");
  }
  const std::string where = At(path_, chunks_[e.chunk].offset) + " (index entry at chunk offset " +
                            std::to_string(e.offset) + ")";
  // The record the entry points to: a whole message record of its connection, in the chunk.
  const std::vector<std::uint8_t>& buf = chunk_data_;
  const size_t pos = e.offset;
  Fields f;
  const std::uint32_t header_len =
      buf.size() - pos >= 4 ? Le<std::uint32_t>(buf.data() + pos) : 0xffffffffu;
  if (buf.size() - pos < 8 || header_len > buf.size() - pos - 8 ||
      !ParseFields(buf.data() + pos + 4, header_len, &f) || f.count("op") == 0 ||
      Op(f, where) != kOpMessage || FieldAs<std::uint32_t>(f, "conn", where) != e.conn) {
    throw IoError(IoErrorCode::kCorrupt,
                  where + ": not a message record of its connection; that message is skipped");
  }
  const size_t data_pos = pos + 8 + header_len;
  const std::uint32_t data_len = Le<std::uint32_t>(buf.data() + data_pos - 4);
  if (data_len > buf.size() - data_pos) {
    throw IoError(IoErrorCode::kCorrupt,
                  where + ": message record overruns the chunk; that message is skipped");
  }
  msg->connection = &connections_.at(e.conn);
  msg->time_ns = e.time_ns;
  msg->data.assign(buf.begin() + data_pos, buf.begin() + data_pos + data_len);
  return true;
}

BagRecordScanner::BagRecordScanner(const std::string& path)
    : path_(path), in_(path, std::ios::binary) {
  CheckBagMagic(path);
  file_size_ = FileSize(in_);
  in_.seekg(kMagicSize);
}

bool BagRecordScanner::Next(RawBagMessage* msg) {
  while (pending_.empty()) {
    if (done_ || !ReadTopLevelRecord()) {
      done_ = true;
      return false;
    }
  }
  *msg = std::move(pending_.front());
  pending_.pop_front();
  return true;
}

bool BagRecordScanner::ReadTopLevelRecord() {
  const auto offset = static_cast<std::uint64_t>(in_.tellg());
  Fields f;
  std::uint32_t data_len = 0;
  if (!ReadRecordHeader(in_, file_size_, path_, &f, &data_len)) {
    if (index_pos_ == 0) missing_index_ = true;
    const bool empty_bag = chunk_count_ == 0 && index_pos_ == file_size_;
    if (index_pos_ != 0 && !empty_bag &&
        (index_pos_ >= file_size_ || chunk_infos_ < chunk_count_)) {
      throw IoError(IoErrorCode::kTruncated, "bag '" + path_ + "' ends at byte " +
                                                 std::to_string(file_size_) +
                                                 " before the end of its index");
    }
    return false;
  }
  std::vector<std::uint8_t> data(data_len);
  in_.read(reinterpret_cast<char*>(data.data()), data_len);
  const std::string where = At(path_, offset);
  switch (Op(f, where)) {
    case kOpBagHeader:
      index_pos_ = FieldAs<std::uint64_t>(f, "index_pos", where);
      chunk_count_ = FieldAs<std::uint32_t>(f, "chunk_count", where);
      break;
    case kOpChunk:
      ParseChunk(f["compression"], FieldAs<std::uint32_t>(f, "size", where), data, offset);
      break;
    case kOpConnection: {
      BagConnection c = ParseConnection(f, data, where);
      connections_.emplace(c.id, std::move(c));  // std::map nodes are stable for the pointers
      break;
    }
    case kOpChunkInfo:
      ++chunk_infos_;
      break;
    case kOpIndex:
      break;
    default:
      throw IoError(IoErrorCode::kCorrupt, where + ": unexpected record op");
  }
  return true;
}

void BagRecordScanner::ParseChunk(const std::string& compression, std::uint32_t size,
                                  std::vector<std::uint8_t>& data, std::uint64_t offset) {
  const std::string where = At(path_, offset);
  const std::vector<std::uint8_t> buf = Decompress(compression, size, data, where);
  std::vector<RawBagMessage> messages;
  size_t pos = 0;
  Fields f;
  while (pos < buf.size()) {
    if (buf.size() - pos < 4)
      throw IoError(IoErrorCode::kCorrupt, where + ": chunk record overruns");
    const std::uint32_t header_len = Le<std::uint32_t>(buf.data() + pos);
    if (header_len > buf.size() - pos - 4 || buf.size() - pos - 4 - header_len < 4 ||
        !ParseFields(buf.data() + pos + 4, header_len, &f) || f.count("op") == 0) {
      throw IoError(IoErrorCode::kCorrupt, where + ": chunk record header does not parse");
    }
    const size_t data_pos = pos + 8 + header_len;
    const std::uint32_t data_len = Le<std::uint32_t>(buf.data() + data_pos - 4);
    if (data_len > buf.size() - data_pos) {
      throw IoError(IoErrorCode::kCorrupt, where + ": chunk record data overruns the chunk");
    }
    const std::vector<std::uint8_t> record(buf.begin() + data_pos,
                                           buf.begin() + data_pos + data_len);
    const std::uint8_t op = Op(f, where);
    if (op == kOpConnection) {
      BagConnection c = ParseConnection(f, record, where);
      connections_.emplace(c.id, std::move(c));
    } else if (op == kOpMessage) {
      const auto conn = connections_.find(FieldAs<std::uint32_t>(f, "conn", where));
      if (conn == connections_.end()) {
        throw IoError(IoErrorCode::kCorrupt, where + ": message of an unknown connection");
      }
      messages.push_back(RawBagMessage{&conn->second, TimeNs(f, where), record});
    } else {
      throw IoError(IoErrorCode::kCorrupt, where + ": unexpected record op inside a chunk");
    }
    pos = data_pos + data_len;
  }
  std::stable_sort(
      messages.begin(), messages.end(),
      [](const RawBagMessage& a, const RawBagMessage& b) { return a.time_ns < b.time_ns; });
  for (RawBagMessage& m : messages) pending_.push_back(std::move(m));
}

}  // namespace ealio::io
