// The ROS bag 2.0 file format read record by record, without rosbag_storage: the fallback
// for bags rosbag cannot open (no index because the writer was killed, truncated files), and
// the structural check that runs before a bag is handed to rosbag.
//
// Format facts: the file starts with "#ROSBAG V2.0\n"; then records, each
// <header_len u32><header><data_len u32><data>, the header a list of <len u32>"name=value"
// fields with an 'op' byte: 0x03 bag header (index_pos u64, conn_count, chunk_count), 0x05
// chunk (compression "none"/"bz2"/"lz4", size = uncompressed size; the data holds connection
// and message records), 0x07 connection (conn, topic; data = a header with type, md5sum,
// message_definition), 0x02 message data (conn u32, time = sec u32 + nsec u32), 0x04 index
// data (ver 1, conn, count; data = count x {time u64, offset u32} into the chunk before it)
// and 0x06 chunk info (the index after the chunks). All integers are little-endian.
// A chunk of more than kMaxChunkSize bytes uncompressed is taken as corrupt: rosbag record
// closes chunks at 768 kB, and only a single message larger than that makes a larger one.
#pragma once

#include <cstdint>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace ealio::io {

constexpr std::uint32_t kMaxChunkSize = 1u << 30;

// Throws IoError kFileMissing, kNotABag or kBadVersion unless `path` starts with the 2.0 magic.
void CheckBagMagic(const std::string& path);

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;
  std::string md5sum;
  std::string definition;
  // A rosbag2 topic: its type as the bag names it ("sensor_msgs/msg/Imu") and serialization
  // ("cdr"); `type` and `md5sum` are then those of the ROS1 message it is converted to.
  // Empty for a ROS1 bag.
  std::string stored_type;
  std::string serialization;
};

struct RawBagMessage {
  const BagConnection* connection = nullptr;
  std::uint64_t time_ns = 0;
  std::vector<std::uint8_t> data;
};

// Reads a closed bag through its index, the way rosbag does, but checking every offset and
// length against the file and the chunk it points into (rosbag trusts them, and reads out of
// bounds on a damaged index). The constructor walks the top-level records (chunk data is
// skipped): the bag header, each chunk and the index records that follow it, and the
// connections and chunk infos of the index. It throws IoError(kCorrupt) naming the file and
// the byte offset if the bag has no complete index or any of it does not add up; such a bag
// can still be read in file order by BagRecordScanner. Chunks are decompressed one at a
// time, when a selected message is first needed.
class BagIndexReader {
 public:
  explicit BagIndexReader(const std::string& path);

  const std::map<std::uint32_t, BagConnection>& connections() const { return connections_; }
  // The time of the bag's first message, 0 for a bag without messages.
  std::uint64_t begin_ns() const { return begin_ns_; }

  // Selects the messages of the connections with `selected(connection)` and a time in
  // [start_ns, end_ns], in time order (equal times in file order), and rewinds to the first.
  template <typename Pred>
  void Select(Pred selected, std::uint64_t start_ns, std::uint64_t end_ns) {
    selection_.clear();
    for (const IndexEntry& e : entries_) {
      if (e.time_ns >= start_ns && e.time_ns <= end_ns && selected(connections_.at(e.conn))) {
        selection_.push_back(e);
      }
    }
    next_ = 0;
  }
  // Next selected message, or false after the last. A chunk that does not decompress, or a
  // record that is not the message the index says, is skipped and described in TakeDamage().
  bool Next(RawBagMessage* msg);
  // What was skipped since the last call, one message each (file, offset, cause).
  std::vector<std::string> TakeDamage();

 private:
  struct Chunk {
    std::uint64_t offset = 0;    // of the chunk record
    std::uint64_t data_pos = 0;  // of its (compressed) data
    std::uint32_t data_len = 0;
    std::uint32_t size = 0;  // uncompressed
    std::string compression;
  };
  struct IndexEntry {
    std::uint64_t time_ns = 0;
    std::uint32_t chunk = 0;   // into chunks_
    std::uint32_t offset = 0;  // of the message record in the uncompressed chunk
    std::uint32_t conn = 0;
  };
  void LoadChunk(std::uint32_t chunk);
  // The entry's message into *msg (true), false if its chunk was found damaged before;
  // throws IoError(kCorrupt) for damage found now.
  bool ReadEntry(const IndexEntry& e, RawBagMessage* msg);

  std::string path_;
  std::ifstream in_;
  std::uint64_t file_size_ = 0;
  std::uint64_t begin_ns_ = 0;
  std::map<std::uint32_t, BagConnection> connections_;
  std::vector<Chunk> chunks_;
  std::vector<IndexEntry> entries_;  // every message, sorted by (time, chunk, offset)
  std::vector<IndexEntry> selection_;
  size_t next_ = 0;
  std::uint32_t loaded_ = 0;  // chunk in chunk_data_, valid if has_loaded_
  bool has_loaded_ = false;
  std::vector<std::uint8_t> chunk_data_;
  std::set<std::uint32_t> bad_chunks_;  // chunks that did not decompress
  std::vector<std::string> damage_;
};

// Reads every message of a bag in file order (chunk by chunk; within a chunk by time),
// decompressing one chunk at a time. Damage throws IoError(kTruncated/kCorrupt) naming the
// file and byte offset, after every complete message before it has been returned.
class BagRecordScanner {
 public:
  explicit BagRecordScanner(const std::string& path);

  // Next message, or false at the clean end of the file.
  bool Next(RawBagMessage* msg);

  const std::map<std::uint32_t, BagConnection>& connections() const { return connections_; }
  // True once the end of the file was reached without an index (the writer was killed).
  bool missing_index() const { return missing_index_; }

 private:
  bool ReadTopLevelRecord();
  void ParseChunk(const std::string& compression, std::uint32_t size,
                  std::vector<std::uint8_t>& data, std::uint64_t offset);

  std::string path_;
  std::ifstream in_;
  std::uint64_t file_size_ = 0;
  std::uint64_t index_pos_ = 0;
  std::uint32_t chunk_count_ = 0;
  std::uint32_t chunk_infos_ = 0;
  bool missing_index_ = false;
  bool done_ = false;
  std::map<std::uint32_t, BagConnection> connections_;
  std::deque<RawBagMessage> pending_;
};

}  // namespace ealio::io
