// Reads an MCAP file's messages (mcap_format.h) in one pass over its data section, one chunk
// at a time: each chunk's messages are sorted by log time (stably), chunks come in file
// order. That is time order for files written as they were recorded (rosbag2's and ours:
// each chunk holds the messages that came after the previous one's); a file whose chunks
// overlap in time gives, across the overlap, each chunk's messages before the next's.
// The summary section, when the footer points to a whole one, gives every channel up front
// (so a missing topic is known before reading) and the first message time.
// Damage: a chunk that does not decompress or fails its CRC is skipped and reported (its
// records are framed, so what follows it is still read); a file cut short, a message of a
// channel, or a channel of a schema, that the file never defined throws, after every
// message before it has been returned.
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>

#include "io/bag_format.h"
#include "io/io_error.h"
#include "io/mcap_format.h"
#include "io/ros2_storage.h"

namespace ealio::io {
namespace {

// Reads the fields of one record's content; throws kCorrupt when they overrun it.
class Fields {
 public:
  Fields(const std::uint8_t* p, size_t n, const std::string& where) : p_(p), n_(n), where_(where) {}
  template <typename T>
  T Get() {
    T v;
    std::memcpy(&v, Take(sizeof(T)), sizeof(T));
    return v;
  }
  std::string String() {
    const auto n = Get<std::uint32_t>();
    const auto* s = Take(n);
    return std::string(reinterpret_cast<const char*>(s), n);
  }
  const std::uint8_t* Take(std::uint64_t n) {
    if (n > n_ - pos_) throw IoError(IoErrorCode::kCorrupt, where_ + ": record fields overrun it");
    pos_ += n;
    return p_ + pos_ - n;
  }
  size_t left() const { return n_ - pos_; }

 private:
  const std::uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
  const std::string& where_;
};

struct Schema {
  std::string name;
  std::string encoding;
};

struct Message {
  std::uint32_t channel = 0;
  std::uint64_t time_ns = 0;
  std::vector<std::uint8_t> data;
};

const char* OpName(std::uint8_t op) {
  switch (op) {
    case mcap::kChunk:
      return "Chunk";
    case mcap::kMessage:
      return "Message";
    case mcap::kChannel:
      return "Channel";
    case mcap::kSchema:
      return "Schema";
    default:
      return "";
  }
}

// One whole lz4 frame into exactly `size` bytes; a call may stop at a block's end, so it
// goes on until the frame is complete.
bool Lz4Frame(const std::uint8_t* in, size_t n, std::uint8_t* out, size_t size) {
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) return false;
  size_t done = 0, used = 0, rc = 1;
  while (rc != 0 && !LZ4F_isError(rc)) {
    size_t out_size = size - done, in_size = n - used;
    rc = LZ4F_decompress(ctx, out + done, &out_size, in + used, &in_size, nullptr);
    done += out_size;
    used += in_size;
    if (out_size == 0 && in_size == 0) break;  // no progress: input or output used up
  }
  LZ4F_freeDecompressionContext(ctx);
  return rc == 0 && done == size && used == n;  // 0: the frame is complete
}

// The chunk's records uncompressed; throws kCorrupt if they do not decompress to `size`.
std::vector<std::uint8_t> Decompress(const std::string& compression, const std::uint8_t* in,
                                     size_t n, std::uint64_t size, const std::string& where) {
  if (size > kMaxChunkSize) {
    throw IoError(IoErrorCode::kCorrupt, where + ": chunk of " + std::to_string(size) +
                                             " bytes uncompressed, more than a file has");
  }
  if (compression.empty()) {
    if (n != size) throw IoError(IoErrorCode::kCorrupt, where + ": chunk size mismatch");
    return std::vector<std::uint8_t>(in, in + n);
  }
  // Not zero-filled: a corrupt chunk that announces a large size and fails early costs no
  // memory beyond what it really decompressed.
  const std::unique_ptr<std::uint8_t[]> out(new std::uint8_t[std::max<std::uint64_t>(size, 1)]);
  bool ok = false;
  if (compression == "zstd") {
    const size_t got = ZSTD_decompress(out.get(), size, in, n);
    ok = !ZSTD_isError(got) && got == size;
  } else if (compression == "lz4") {
    ok = Lz4Frame(in, n, out.get(), size);
  } else {
    throw IoError(IoErrorCode::kCorrupt,
                  where + ": unknown chunk compression '" + compression + "'");
  }
  if (!ok) {
    throw IoError(IoErrorCode::kCorrupt, where + ": " + compression + " chunk does not decompress");
  }
  return std::vector<std::uint8_t>(out.get(), out.get() + size);
}

class McapReader : public Ros2StorageReader {
 public:
  explicit McapReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    std::error_code ec;
    if (!in_ || !std::filesystem::is_regular_file(path, ec)) {
      throw IoError(IoErrorCode::kFileMissing, "cannot open mcap '" + path + "'");
    }
    size_ = std::filesystem::file_size(path, ec);
    char magic[mcap::kMagicSize] = {};
    in_.read(magic, mcap::kMagicSize);
    if (in_.gcount() != mcap::kMagicSize || std::memcmp(magic, mcap::kMagic, 5) != 0) {
      throw IoError(IoErrorCode::kNotABag, "'" + path + "' is not an MCAP file (no MCAP magic)");
    }
    if (std::memcmp(magic, mcap::kMagic, mcap::kMagicSize) != 0) {
      throw IoError(IoErrorCode::kBadVersion, "mcap '" + path + "' has major version '" +
                                                  std::string(1, magic[5]) + "'; only 0 is read");
    }
    footer_ = ReadFooter();
    if (footer_ && footer_->summary_start != 0) {
      try {
        ReadSummary(footer_->summary_start);
        complete_ = true;
      } catch (const IoError&) {
        // A summary that does not add up: the channels are learnt from the data section.
        channels_.clear();
        schemas_.clear();
        stats_begin_.reset();
      }
    }
    pos_ = mcap::kMagicSize;
  }

  const std::map<std::uint32_t, Ros2Topic>& topics() const override { return channels_; }
  bool complete_topics() const override { return complete_; }

  std::uint64_t BeginNs() override {
    if (stats_begin_) return *stats_begin_;
    while (pending_.empty() && !done_ && !error_) ReadRecord();
    return pending_.empty() ? 0 : pending_.front().time_ns;
  }

  void Select(const std::vector<std::string>& topics, std::uint64_t start_ns,
              std::uint64_t end_ns) override {
    topics_ = topics;
    start_ns_ = start_ns;
    end_ns_ = end_ns;
    std::deque<Message> kept;
    for (Message& m : pending_) {
      if (Wanted(m)) kept.push_back(std::move(m));
    }
    pending_.swap(kept);
  }

  bool Next(Ros2Record* record) override {
    while (pending_.empty()) {
      if (error_) throw *error_;
      if (done_) return false;
      ReadRecord();
    }
    Message& m = pending_.front();
    record->topic_id = m.channel;
    record->time_ns = m.time_ns;
    record->data = std::move(m.data);
    pending_.pop_front();
    return true;
  }

  std::vector<std::string> TakeDamage() override {
    std::vector<std::string> out;
    out.swap(damage_);
    return out;
  }

 private:
  struct Footer {
    std::uint64_t summary_start = 0;
  };

  std::string At(std::uint64_t offset) const {
    return "mcap '" + path_ + "' at byte " + std::to_string(offset);
  }

  std::vector<std::uint8_t> ReadAt(std::uint64_t offset, std::uint64_t n) {
    std::vector<std::uint8_t> b(n);
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(n));
    if (static_cast<std::uint64_t>(in_.gcount()) != n) {
      throw IoError(IoErrorCode::kTruncated,
                    At(offset) + ": cannot read " + std::to_string(n) + " bytes");
    }
    return b;
  }

  // The footer, if the file ends with one and the trailing magic.
  std::optional<Footer> ReadFooter() {
    const std::uint64_t need = mcap::kFooterRecordSize + mcap::kMagicSize;
    if (size_ < mcap::kMagicSize + need) return std::nullopt;
    const std::uint64_t at = size_ - need;
    const std::vector<std::uint8_t> b = ReadAt(at, need);
    std::uint64_t len = 0;
    std::memcpy(&len, b.data() + 1, 8);
    if (b[0] != mcap::kFooter || len != 20 ||
        std::memcmp(b.data() + mcap::kFooterRecordSize, mcap::kMagic, mcap::kMagicSize) != 0) {
      return std::nullopt;
    }
    Footer f;
    std::memcpy(&f.summary_start, b.data() + 9, 8);
    footer_at_ = at;
    return f;
  }

  void ReadSummary(std::uint64_t start) {
    if (start < mcap::kMagicSize || start > footer_at_) {
      throw IoError(IoErrorCode::kCorrupt, At(start) + ": summary outside the file");
    }
    const std::vector<std::uint8_t> b = ReadAt(start, footer_at_ - start);
    for (size_t pos = 0; pos < b.size();) {
      if (b.size() - pos < 9)
        throw IoError(IoErrorCode::kCorrupt, At(start + pos) + ": summary record overruns");
      std::uint64_t len = 0;
      std::memcpy(&len, b.data() + pos + 1, 8);
      if (len > b.size() - pos - 9)
        throw IoError(IoErrorCode::kCorrupt, At(start + pos) + ": summary record overruns");
      const std::string where = At(start + pos);
      Fields f(b.data() + pos + 9, len, where);
      if (b[pos] == mcap::kStatistics) {
        const auto count = f.Get<std::uint64_t>();
        f.Take(2 + 4 + 4 + 4 + 4);  // schema, channel, attachment, metadata, chunk counts
        const auto begin = f.Get<std::uint64_t>();
        if (count > 0) stats_begin_ = begin;
      } else {
        Definition(b[pos], f, where);
      }
      pos += 9 + len;
    }
  }

  // A Schema or Channel record into the tables; other records are not needed.
  void Definition(std::uint8_t op, Fields& f, const std::string& where) {
    if (op == mcap::kSchema) {
      const auto id = f.Get<std::uint16_t>();
      Schema s;
      s.name = f.String();
      s.encoding = f.String();
      schemas_[id] = s;
    } else if (op == mcap::kChannel) {
      Ros2Topic t;
      t.id = f.Get<std::uint16_t>();
      const auto schema = f.Get<std::uint16_t>();
      t.name = f.String();
      t.encoding = f.String();
      if (schema != 0) {
        const auto it = schemas_.find(schema);
        if (it == schemas_.end()) {
          throw IoError(IoErrorCode::kCorrupt, where + ": channel " + std::to_string(t.id) + " (" +
                                                   t.name + ") refers to schema " +
                                                   std::to_string(schema) +
                                                   ", which the file has not defined");
        }
        t.type = it->second.name;
      }
      channels_[t.id] = t;
    }
  }

  bool Wanted(const Message& m) const {
    if (m.time_ns < start_ns_ || m.time_ns > end_ns_) return false;
    if (topics_.empty()) return true;
    const std::string& name = channels_.at(m.channel).name;
    return std::find(topics_.begin(), topics_.end(), name) != topics_.end();
  }

  // One record of the data section; the end of the data section sets done_, an error error_.
  void ReadRecord() {
    try {
      ReadRecordOrThrow();
    } catch (const IoError& e) {
      error_ = e;
    }
  }

  void ReadRecordOrThrow() {
    const std::string where = At(pos_);
    if (size_ - pos_ < 9) {
      throw IoError(IoErrorCode::kTruncated,
                    where + (size_ == pos_ ? ": file ends" : ": file ends inside a record") +
                        " before the end of its data section (no DataEnd, footer)");
    }
    const std::vector<std::uint8_t> head = ReadAt(pos_, 9);
    std::uint64_t len = 0;
    std::memcpy(&len, head.data() + 1, 8);
    const std::uint8_t op = head[0];
    if (len > size_ - pos_ - 9) {
      throw IoError(IoErrorCode::kTruncated, where + ": file ends inside a " + OpName(op) +
                                                 " record (" + std::to_string(len) +
                                                 " bytes announced, " +
                                                 std::to_string(size_ - pos_ - 9) + " left)");
    }
    const std::uint64_t content = pos_ + 9;
    pos_ = content + len;
    if (op == mcap::kDataEnd || op == mcap::kFooter) {
      done_ = true;
      if (!footer_) {
        throw IoError(IoErrorCode::kTruncated, "mcap '" + path_ + "' ends at byte " +
                                                   std::to_string(size_) + " before its footer");
      }
      return;
    }
    if (op != mcap::kSchema && op != mcap::kChannel && op != mcap::kMessage && op != mcap::kChunk) {
      return;  // indexes, attachments, metadata: not needed to read the messages
    }
    const std::vector<std::uint8_t> b = ReadAt(content, len);
    Fields f(b.data(), b.size(), where);
    if (op == mcap::kChunk) return ReadChunk(f, where);
    std::vector<Message> one;
    Inner(op, f, where, &one);
    for (Message& m : one) pending_.push_back(std::move(m));
  }

  void ReadChunk(Fields& f, const std::string& where) {
    const auto first = f.Get<std::uint64_t>();
    const auto last = f.Get<std::uint64_t>();
    const auto size = f.Get<std::uint64_t>();
    const auto crc = f.Get<std::uint32_t>();
    const std::string compression = f.String();
    const auto n = f.Get<std::uint64_t>();
    const std::uint8_t* records = f.Take(n);
    // Outside the window: not decompressed, when the summary gave every channel (a chunk may
    // hold the definitions that later chunks' messages need).
    if (complete_ && (last < start_ns_ || first > end_ns_)) return;
    std::vector<std::uint8_t> buf;
    try {
      buf = Decompress(compression, records, n, size, where);
      if (crc != 0 && crc32(0, buf.data(), static_cast<uInt>(buf.size())) != crc) {
        throw IoError(IoErrorCode::kCorrupt, where + ": chunk fails its CRC");
      }
    } catch (const IoError& e) {
      damage_.push_back(std::string(e.what()) + "; the messages of this chunk are skipped");
      return;
    }
    std::vector<Message> messages;
    for (size_t pos = 0; pos < buf.size();) {
      const std::string inner = where + " (chunk offset " + std::to_string(pos) + ")";
      Fields r(buf.data() + pos, buf.size() - pos, inner);
      const auto op = r.Get<std::uint8_t>();
      const auto len = r.Get<std::uint64_t>();
      Fields content(r.Take(len), len, inner);
      try {
        Inner(op, content, inner, &messages);
      } catch (const IoError&) {
        Keep(messages);  // the messages before the record that failed
        throw;
      }
      pos += 9 + len;
    }
    Keep(messages);
  }

  void Keep(std::vector<Message>& messages) {
    std::stable_sort(messages.begin(), messages.end(),
                     [](const Message& a, const Message& b) { return a.time_ns < b.time_ns; });
    for (Message& m : messages) pending_.push_back(std::move(m));
    messages.clear();
  }

  // A record outside a chunk or inside one: Schema, Channel or Message.
  void Inner(std::uint8_t op, Fields& f, const std::string& where, std::vector<Message>* out) {
    if (op != mcap::kMessage) return Definition(op, f, where);
    Message m;
    m.channel = f.Get<std::uint16_t>();
    f.Take(4);  // sequence
    m.time_ns = f.Get<std::uint64_t>();
    f.Take(8);  // publish time
    const size_t n = f.left();
    const std::uint8_t* data = f.Take(n);
    if (!channels_.count(m.channel)) {
      throw IoError(IoErrorCode::kCorrupt, where + ": message of channel " +
                                               std::to_string(m.channel) +
                                               ", which the file has not defined");
    }
    if (!Wanted(m)) return;
    m.data.assign(data, data + n);
    out->push_back(std::move(m));
  }

  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
  std::optional<Footer> footer_;
  std::uint64_t footer_at_ = 0;
  bool complete_ = false;
  std::optional<std::uint64_t> stats_begin_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint32_t, Ros2Topic> channels_;
  std::vector<std::string> topics_;
  std::uint64_t start_ns_ = 0;
  std::uint64_t end_ns_ = std::numeric_limits<std::uint64_t>::max();
  bool done_ = false;
  std::optional<IoError> error_;
  std::deque<Message> pending_;
  std::vector<std::string> damage_;
};

}  // namespace

std::unique_ptr<Ros2StorageReader> OpenMcapStorage(const std::string& path) {
  return std::make_unique<McapReader>(path);
}

}  // namespace ealio::io
