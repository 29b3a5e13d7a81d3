// One storage file of a rosbag2 (an SQLite .db3 or an .mcap), read and written as it
// stores messages: topics with their ROS2 type and serialization, and serialized (CDR)
// messages with their receive times. ros2_source.cc turns a reader into a BagSource.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/bag_writer.h"

namespace ealio::io {

struct Ros2Topic {
  std::uint32_t id = 0;
  std::string name;
  std::string type;      // "sensor_msgs/msg/Imu"
  std::string encoding;  // serialization format: "cdr" (or "ros1" in an MCAP of ROS1 messages)
};

struct Ros2Record {
  std::uint32_t topic_id = 0;
  std::uint64_t time_ns = 0;  // receive (log) time
  std::vector<std::uint8_t> data;
};

class Ros2StorageReader {
 public:
  virtual ~Ros2StorageReader() = default;
  // Topics known so far (by id; the map's nodes stay put): all of them if complete_topics().
  virtual const std::map<std::uint32_t, Ros2Topic>& topics() const = 0;
  virtual bool complete_topics() const = 0;
  // The time of the file's first message (0 without messages); may read ahead to find it.
  virtual std::uint64_t BeginNs() = 0;
  // Restricts Next to the topics named (empty: all) and times in [start_ns, end_ns]. Called
  // once, before the first Next.
  virtual void Select(const std::vector<std::string>& topics, std::uint64_t start_ns,
                      std::uint64_t end_ns) = 0;
  // The next message in time order; false at the end. Throws IoError.
  virtual bool Next(Ros2Record* record) = 0;
  // Damage skipped since the last call, one description each (reading went on past it).
  virtual std::vector<std::string> TakeDamage() { return {}; }
};

// Throw IoError kFileMissing, kNotABag (not an SQLite database / MCAP file, or no rosbag2
// tables), kTruncated or kCorrupt.
std::unique_ptr<Ros2StorageReader> OpenSqliteStorage(const std::string& path);
std::unique_ptr<Ros2StorageReader> OpenMcapStorage(const std::string& path);

class Ros2StorageWriter {
 public:
  virtual ~Ros2StorageWriter() = default;
  // `definition`: the ros2msg text (MCAP's Schema record; unused by SQLite).
  virtual void AddTopic(const Ros2Topic& topic, const std::string& definition) = 0;
  // Messages in the order written; each throws IoError(kWriteFailed).
  virtual void Write(std::uint32_t topic_id, std::uint64_t time_ns,
                     const std::vector<std::uint8_t>& data) = 0;
  virtual void Close() = 0;
};

// A rosbag2 folder: `dir`/metadata.yaml and `dir`/<name of dir>_0.db3.
std::unique_ptr<Ros2StorageWriter> CreateSqliteBag(const std::string& dir);
// One .mcap file, chunks of about `chunk_bytes` (0: 768 kB) compressed as given (kNone,
// kZstd, kLz4; kBz2 throws kWriteFailed), with message indexes and a summary section.
std::unique_ptr<Ros2StorageWriter> CreateMcapFile(const std::string& path,
                                                  BagCompression compression,
                                                  std::uint32_t chunk_bytes);

}  // namespace ealio::io
