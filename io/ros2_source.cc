#include "io/ros2_source.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <utility>

#include "io/cdr.h"
#include "io/io_error.h"
#include "io/message_decode.h"
#include "io/ros2_storage.h"

namespace ealio::io {
namespace {

namespace fs = std::filesystem;

enum class Storage { kNone, kSqlite, kMcap };

constexpr char kSqliteMagic[] = "SQLite format 3";  // and its NUL: 16 bytes
constexpr char kMcapMagic[] = "\x89MCAP0\r\n";

// What a storage file is, by its extension, else by its first bytes.
Storage StorageOf(const fs::path& path) {
  if (path.extension() == ".db3") return Storage::kSqlite;
  if (path.extension() == ".mcap") return Storage::kMcap;
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof(head));
  if (in.gcount() == 16 && std::memcmp(head, kSqliteMagic, 16) == 0) return Storage::kSqlite;
  if (in.gcount() >= 8 && std::memcmp(head, kMcapMagic, 8) == 0) return Storage::kMcap;
  return Storage::kNone;
}

// metadata.yaml's relative_file_paths: the "- name" lines after that key, read as lines (the
// one list needed does not warrant a YAML parser here).
std::vector<std::string> MetadataFiles(const fs::path& dir) {
  std::ifstream in(dir / "metadata.yaml");
  std::vector<std::string> files;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    const std::string item = line.substr(first);
    if (inside && item.rfind("- ", 0) == 0) {
      std::string name = item.substr(2);
      name.erase(name.find_last_not_of(" \r\"'") + 1);
      name.erase(0, name.find_first_not_of(" \"'"));
      files.push_back((dir / name).string());
      continue;
    }
    inside = item.rfind("relative_file_paths:", 0) == 0;
  }
  return files;
}

// metadata.yaml's compression_format ("" when the bag is not compressed).
std::string MetadataCompression(const fs::path& dir) {
  std::ifstream in(dir / "metadata.yaml");
  for (std::string line; std::getline(in, line);) {
    const auto key = line.find("compression_format:");
    if (key == std::string::npos) continue;
    std::string value = line.substr(key + 19);
    value.erase(0, value.find_first_not_of(" \"'"));
    value.erase(value.find_last_not_of(" \r\"'") + 1);
    return value;
  }
  return "";
}

std::vector<std::string> FolderFiles(const fs::path& dir) {
  const std::string compression = MetadataCompression(dir);
  if (!compression.empty()) {
    // rosbag2's own compression (whole files, or each message's data): MCAP's compressed
    // chunks are read, this is not.
    throw IoError(IoErrorCode::kNotABag, "rosbag2 '" + dir.string() +
                                             "' is compressed by rosbag2 (" + compression +
                                             "), which is not read; record or convert it "
                                             "without --compression-format (MCAP chunk "
                                             "compression is read)");
  }
  std::vector<std::string> files = MetadataFiles(dir);
  if (!files.empty()) return files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const auto ext = e.path().extension();
    if (e.is_regular_file() && (ext == ".db3" || ext == ".mcap"))
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The ROS1 type a stored topic is converted to, if ealio reads it.
bool ReadType(const Ros2Topic& t, MessageType* type) {
  if (t.encoding == "cdr") return FromRos2TypeName(t.type, type);
  if (t.encoding != "ros1") return false;  // an MCAP of ROS1 messages: already that
  for (MessageType m : {MessageType::kImu, MessageType::kPointCloud2, MessageType::kLivoxCustom,
                        MessageType::kPoseStamped, MessageType::kOdometry}) {
    if (t.type == DataTypeName(m)) {
      *type = m;
      return true;
    }
  }
  return false;
}

std::unique_ptr<Ros2StorageReader> OpenStorage(const std::string& path) {
  if (StorageOf(path) == Storage::kMcap) return OpenMcapStorage(path);
  return OpenSqliteStorage(path);
}

class Ros2Source : public BagSource {
 public:
  Ros2Source(const std::vector<std::string>& files, const std::vector<std::string>& topics,
             const SourceWindow& window)
      : format_(StorageOf(files.front()) == Storage::kMcap ? "rosbag2 mcap" : "rosbag2 sqlite3") {
    std::uint64_t begin = 0;
    for (const std::string& f : files) {
      readers_.push_back(OpenStorage(f));
      const std::uint64_t b = readers_.back()->BeginNs();
      if (b != 0 && (begin == 0 || b < begin)) begin = b;
    }
    std::uint64_t start = 0, end = 0;
    WindowRange(window, begin, &start, &end);
    for (auto& r : readers_) r->Select(topics, start, end);
  }

  bool Next(SourceMessage* msg) override {
    for (; current_ < readers_.size(); ++current_) {
      Ros2Record record;
      const bool more = readers_[current_]->Next(&record);
      TakeReaderDamage();
      if (!more) continue;
      const Ros2Topic& topic = readers_[current_]->topics().at(record.topic_id);
      const Conn& c = Connection(current_, topic);
      msg->connection = &c.connection;
      msg->time_ns = record.time_ns;
      msg->error.clear();
      msg->data.clear();
      if (!c.convert) {
        msg->data = std::move(record.data);
        return true;
      }
      try {
        msg->data = CdrToRos1(c.type, record.data.data(), record.data.size());
      } catch (const IoError& e) {
        msg->error = e.what();
      }
      return true;
    }
    return false;
  }

  std::vector<BagConnection> Connections() const override {
    std::vector<BagConnection> out;
    for (size_t i = 0; i < readers_.size(); ++i) {
      for (const auto& [id, topic] : readers_[i]->topics()) {
        BagConnection c = Connection(i, topic).connection;
        const bool known = std::any_of(out.begin(), out.end(), [&](const BagConnection& o) {
          return o.topic == c.topic && o.type == c.type;
        });
        if (!known) out.push_back(std::move(c));
      }
    }
    return out;
  }

  bool indexed() const override {
    return std::all_of(readers_.begin(), readers_.end(),
                       [](const auto& r) { return r->complete_topics(); });
  }

  std::vector<std::string> TakeDamage() override {
    TakeReaderDamage();
    std::vector<std::string> out;
    out.swap(damage_);
    return out;
  }

  std::string format() const override { return format_; }

 private:
  struct Conn {
    BagConnection connection;
    bool convert = false;  // CDR of a type ealio reads
    MessageType type = MessageType::kImu;
  };

  void TakeReaderDamage() {
    if (current_ >= readers_.size()) return;
    for (std::string& d : readers_[current_]->TakeDamage()) damage_.push_back(std::move(d));
  }

  // One connection per file and topic id, made when first asked for; the map's nodes stay put
  // for the messages that point to them.
  const Conn& Connection(size_t file, const Ros2Topic& t) const {
    const auto key = std::make_pair(file, t.id);
    auto it = connections_.find(key);
    if (it != connections_.end()) return it->second;
    Conn c;
    c.connection.id = static_cast<std::uint32_t>(connections_.size());
    c.connection.topic = t.name;
    c.connection.type = t.type;
    c.connection.stored_type = t.type;
    c.connection.serialization = t.encoding;
    if (ReadType(t, &c.type)) {
      c.convert = t.encoding == "cdr";
      c.connection.type = DataTypeName(c.type);
      c.connection.md5sum = Md5Sum(c.type);
    }
    return connections_.emplace(key, std::move(c)).first->second;
  }

  std::string format_;
  std::vector<std::unique_ptr<Ros2StorageReader>> readers_;
  size_t current_ = 0;
  mutable std::map<std::pair<size_t, std::uint32_t>, Conn> connections_;
  std::vector<std::string> damage_;
};

}  // namespace

std::vector<std::string> Ros2StorageFiles(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) return FolderFiles(p);
  if (p.filename() == "metadata.yaml") return FolderFiles(p.parent_path());
  if (fs::is_regular_file(p, ec) && StorageOf(p) != Storage::kNone) return {path};
  if (!fs::exists(p, ec) && (p.extension() == ".db3" || p.extension() == ".mcap")) return {path};
  return {};
}

std::unique_ptr<BagSource> OpenRos2Source(const std::string& path,
                                          const std::vector<std::string>& topics,
                                          const SourceWindow& window) {
  std::error_code ec;
  const std::vector<std::string> files = Ros2StorageFiles(path);
  if (files.empty()) {
    if (!fs::is_directory(path, ec)) return nullptr;  // the ROS1 checks say what it is
    throw IoError(IoErrorCode::kFileMissing,
                  "bag '" + path +
                      "' is not a regular file and not a rosbag2 folder (no metadata.yaml, "
                      ".db3 or .mcap in it); a ROS1 bag is given as the file itself");
  }
  return std::make_unique<Ros2Source>(files, topics, window);
}

}  // namespace ealio::io
