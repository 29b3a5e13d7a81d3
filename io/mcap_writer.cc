// Writes an MCAP file as rosbag2's mcap plugin lays one out (profile "ros2", ros2msg schemas,
// cdr channels): Schema and Channel records before the first chunk that uses them, messages
// in chunks each followed by one Message Index record per channel, then DataEnd and a
// summary (schemas, channels, Statistics, Chunk Indexes) with Summary Offset records, the
// Footer and the magic (mcap_format.h).
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <fstream>
#include <map>

#include "io/io_error.h"
#include "io/mcap_format.h"
#include "io/ros2_storage.h"

namespace ealio::io {
namespace {

constexpr std::uint32_t kDefaultChunkBytes = 768 * 1024;

using mcap::Bytes;
using mcap::Record;

struct ChunkIndex {
  std::uint64_t first = 0, last = 0, offset = 0, length = 0;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
  std::uint64_t index_length = 0;
  std::uint64_t compressed = 0, uncompressed = 0;
};

class McapWriter : public Ros2StorageWriter {
 public:
  McapWriter(const std::string& path, BagCompression compression, std::uint32_t chunk_bytes)
      : path_(path),
        out_(path, std::ios::binary | std::ios::trunc),
        chunk_bytes_(chunk_bytes > 0 ? chunk_bytes : kDefaultChunkBytes) {
    if (compression == BagCompression::kZstd) compression_ = "zstd";
    if (compression == BagCompression::kLz4) compression_ = "lz4";
    if (compression == BagCompression::kBz2) {
      throw IoError(IoErrorCode::kWriteFailed, "mcap '" + path + "': MCAP has no bz2 chunks");
    }
    if (!out_) throw IoError(IoErrorCode::kWriteFailed, "cannot create mcap '" + path + "'");
    out_.write(mcap::kMagic, mcap::kMagicSize);
    pos_ = mcap::kMagicSize;
    Bytes header;
    header.PutString("ros2");
    header.PutString("ealio");
    Emit(Record(mcap::kHeader, header.data()));
  }

  void AddTopic(const Ros2Topic& topic, const std::string& definition) override {
    auto schema = schema_ids_.find(topic.type);
    if (schema == schema_ids_.end()) {
      const auto id = static_cast<std::uint16_t>(schema_ids_.size() + 1);
      schema = schema_ids_.emplace(topic.type, id).first;
      Bytes s;
      s.Put(id);
      s.PutString(topic.type);
      s.PutString("ros2msg");
      s.PutString(definition);
      schemas_.push_back(Record(mcap::kSchema, s.data()));
      Emit(schemas_.back());
    }
    Bytes c;
    c.Put(static_cast<std::uint16_t>(topic.id));
    c.Put(schema->second);
    c.PutString(topic.name);
    c.PutString(topic.encoding);
    c.Put(std::uint32_t{0});  // metadata: an empty map
    channels_.push_back(Record(mcap::kChannel, c.data()));
    Emit(channels_.back());
  }

  void Write(std::uint32_t topic_id, std::uint64_t time_ns,
             const std::vector<std::uint8_t>& data) override {
    const auto channel = static_cast<std::uint16_t>(topic_id);
    if (chunk_.data().empty()) chunk_first_ = chunk_last_ = time_ns;
    chunk_first_ = std::min(chunk_first_, time_ns);
    chunk_last_ = std::max(chunk_last_, time_ns);
    index_[channel].push_back({time_ns, chunk_.data().size()});
    Bytes m;
    m.Put(channel);
    m.Put(sequence_[channel]++);
    m.Put(time_ns);  // log time
    m.Put(time_ns);  // publish time
    m.PutRaw(data);
    chunk_.PutRaw(Record(mcap::kMessage, m.data()));
    begin_ = messages_ == 0 ? time_ns : std::min(begin_, time_ns);
    end_ = std::max(end_, time_ns);
    ++messages_;
    ++counts_[channel];
    if (chunk_.data().size() >= chunk_bytes_) FlushChunk();
  }

  void Close() override {
    FlushChunk();
    Bytes data_end;
    data_end.Put(std::uint32_t{0});  // data section CRC: not computed
    Emit(Record(mcap::kDataEnd, data_end.data()));
    const std::uint64_t summary_start = pos_;
    std::vector<std::uint8_t> offsets;
    Group(mcap::kSchema, schemas_, &offsets);
    Group(mcap::kChannel, channels_, &offsets);
    Group(mcap::kStatistics, {Statistics()}, &offsets);
    std::vector<std::vector<std::uint8_t>> indexes;
    for (const ChunkIndex& c : chunk_indexes_) indexes.push_back(ChunkIndexRecord(c));
    Group(mcap::kChunkIndex, indexes, &offsets);
    const std::uint64_t offsets_start = pos_;
    Emit(offsets);
    Bytes footer;
    footer.Put(summary_start);
    footer.Put(offsets_start);
    footer.Put(std::uint32_t{0});  // summary CRC: not computed
    Emit(Record(mcap::kFooter, footer.data()));
    out_.write(mcap::kMagic, mcap::kMagicSize);
    out_.close();
    if (!out_) throw IoError(IoErrorCode::kWriteFailed, "mcap '" + path_ + "': write failed");
  }

 private:
  void Emit(const std::vector<std::uint8_t>& bytes) {
    out_.write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    pos_ += bytes.size();
    if (!out_) throw IoError(IoErrorCode::kWriteFailed, "mcap '" + path_ + "': write failed");
  }

  // Records of one opcode in the summary, and the Summary Offset record that finds them.
  void Group(mcap::Op op, const std::vector<std::vector<std::uint8_t>>& records,
             std::vector<std::uint8_t>* offsets) {
    if (records.empty()) return;
    const std::uint64_t start = pos_;
    for (const auto& r : records) Emit(r);
    Bytes o;
    o.Put(static_cast<std::uint8_t>(op));
    o.Put(start);
    o.Put(pos_ - start);
    const auto r = Record(mcap::kSummaryOffset, o.data());
    offsets->insert(offsets->end(), r.begin(), r.end());
  }

  std::vector<std::uint8_t> Compress(const std::vector<std::uint8_t>& in) const {
    if (compression_.empty()) return in;
    std::vector<std::uint8_t> out;
    size_t n = 0;
    if (compression_ == "zstd") {
      out.resize(ZSTD_compressBound(in.size()));
      n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 3);
      if (ZSTD_isError(n))
        throw IoError(IoErrorCode::kWriteFailed, "mcap '" + path_ + "': zstd failed");
    } else {
      out.resize(LZ4F_compressFrameBound(in.size(), nullptr));
      n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), nullptr);
      if (LZ4F_isError(n))
        throw IoError(IoErrorCode::kWriteFailed, "mcap '" + path_ + "': lz4 failed");
    }
    out.resize(n);
    return out;
  }

  void FlushChunk() {
    std::vector<std::uint8_t>& records = chunk_.data();
    if (records.empty()) return;
    const std::vector<std::uint8_t> compressed = Compress(records);
    Bytes c;
    c.Put(chunk_first_);
    c.Put(chunk_last_);
    c.Put(static_cast<std::uint64_t>(records.size()));
    c.Put(static_cast<std::uint32_t>(crc32(0, records.data(), static_cast<uInt>(records.size()))));
    c.PutString(compression_);
    c.Put(static_cast<std::uint64_t>(compressed.size()));
    c.PutRaw(compressed);
    ChunkIndex index{chunk_first_, chunk_last_, pos_, 0, {}, 0, compressed.size(), records.size()};
    Emit(Record(mcap::kChunk, c.data()));
    index.length = pos_ - index.offset;
    const std::uint64_t indexes_start = pos_;
    for (const auto& [channel, entries] : index_) {
      Bytes m;
      m.Put(channel);
      m.Put(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [time, offset] : entries) {
        m.Put(time);
        m.Put(static_cast<std::uint64_t>(offset));
      }
      index.index_offsets[channel] = pos_;
      Emit(Record(mcap::kMessageIndex, m.data()));
    }
    index.index_length = pos_ - indexes_start;
    chunk_indexes_.push_back(index);
    records.clear();
    index_.clear();
  }

  std::vector<std::uint8_t> ChunkIndexRecord(const ChunkIndex& c) const {
    Bytes r;
    r.Put(c.first);
    r.Put(c.last);
    r.Put(c.offset);
    r.Put(c.length);
    r.Put(static_cast<std::uint32_t>(c.index_offsets.size() * 10));
    for (const auto& [channel, offset] : c.index_offsets) {
      r.Put(channel);
      r.Put(offset);
    }
    r.Put(c.index_length);
    r.PutString(compression_);
    r.Put(c.compressed);
    r.Put(c.uncompressed);
    return Record(mcap::kChunkIndex, r.data());
  }

  std::vector<std::uint8_t> Statistics() const {
    Bytes s;
    s.Put(messages_);
    s.Put(static_cast<std::uint16_t>(schemas_.size()));
    s.Put(static_cast<std::uint32_t>(channels_.size()));
    s.Put(std::uint32_t{0});  // attachments
    s.Put(std::uint32_t{0});  // metadata
    s.Put(static_cast<std::uint32_t>(chunk_indexes_.size()));
    s.Put(begin_);
    s.Put(end_);
    s.Put(static_cast<std::uint32_t>(counts_.size() * 10));
    for (const auto& [channel, count] : counts_) {
      s.Put(channel);
      s.Put(count);
    }
    return Record(mcap::kStatistics, s.data());
  }

  std::string path_;
  std::ofstream out_;
  std::uint64_t pos_ = 0;  // bytes written so far
  std::uint32_t chunk_bytes_;
  std::string compression_;
  std::map<std::string, std::uint16_t> schema_ids_;
  std::vector<std::vector<std::uint8_t>> schemas_, channels_;
  Bytes chunk_;
  std::uint64_t chunk_first_ = 0, chunk_last_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, size_t>>> index_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t messages_ = 0, begin_ = 0, end_ = 0;
};

}  // namespace

std::unique_ptr<Ros2StorageWriter> CreateMcapFile(const std::string& path,
                                                  BagCompression compression,
                                                  std::uint32_t chunk_bytes) {
  return std::make_unique<McapWriter>(path, compression, chunk_bytes);
}

}  // namespace ealio::io
