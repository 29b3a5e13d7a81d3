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
// data and 0x06 chunk info (the index after the chunks). All integers are little-endian.
#pragma once

#include <cstdint>
#include <deque>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace ealio::io {

// Throws IoError kFileMissing, kNotABag or kBadVersion unless `path` starts with the 2.0 magic.
void CheckBagMagic(const std::string& path);

struct BagConnection {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;
  std::string md5sum;
  std::string definition;
};

struct RawBagMessage {
  const BagConnection* connection = nullptr;
  std::uint64_t time_ns = 0;
  std::vector<std::uint8_t> data;
};

// The result of walking the top-level records (chunk data is skipped, not decompressed).
struct BagLayout {
  std::uint64_t file_size = 0;
  std::uint64_t index_pos = 0;  // 0: the writer never wrote an index
  std::uint32_t chunk_count = 0;
  bool complete = false;  // every record whole and the index present where the header says
  std::string problem;    // why not complete
};

// Walks the top-level records of the bag. Never throws for damage; reports it in `problem`.
BagLayout InspectBagLayout(const std::string& path);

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
  void AddConnection(const std::map<std::string, std::string>& header,
                     const std::vector<std::uint8_t>& data, std::uint64_t offset);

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
