// rosbag2's SQLite storage (the sqlite3 plugin). Schema facts: a table
// topics(id INTEGER PRIMARY KEY, name TEXT, type TEXT, serialization_format TEXT,
// offered_qos_profiles TEXT) (later distros add columns, which are not read) and
// messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER (ns), data BLOB),
// with an index on timestamp. Messages are read ORDER BY timestamp, id: time order, equal
// times in the order they were written.
//
// A damaged file: SQLite reports it when a page is read, so the messages before the damage
// come out and then the error is thrown. The file header announces the database's size
// (page size at byte 16, page count at byte 28, valid when the change counter at 24 equals
// the version at 92); a file shorter than that is reported as cut. A cut file (a recorder
// killed) is read without its timestamp index, whose pages may be the lost ones, in the
// order its rows were written: a recording's receive order, which is time order.
#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "io/io_error.h"
#include "io/ros2_storage.h"

namespace ealio::io {
namespace {

namespace fs = std::filesystem;

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* q) const { sqlite3_finalize(q); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

std::uint32_t Be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         p[3];
}

// "" for a whole file; otherwise what the header says the file lacks.
std::string CheckSqliteHeader(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw IoError(IoErrorCode::kFileMissing, "cannot open rosbag2 sqlite file '" + path + "'");
  }
  std::ifstream in(path, std::ios::binary);
  unsigned char h[100] = {};
  in.read(reinterpret_cast<char*>(h), sizeof(h));
  if (in.gcount() < 16 || std::memcmp(h, "SQLite format 3", 16) != 0) {
    throw IoError(IoErrorCode::kNotABag, "'" + path +
                                             "' is not an SQLite database (no 'SQLite format 3' "
                                             "header), so not a rosbag2 .db3");
  }
  if (in.gcount() < 100) {
    throw IoError(IoErrorCode::kTruncated,
                  "rosbag2 sqlite file '" + path + "' is cut inside its header");
  }
  const std::uint64_t page_size = (h[16] << 8 | h[17]) == 1 ? 65536 : (h[16] << 8 | h[17]);
  const std::uint64_t pages = Be32(h + 28);
  const std::uint64_t size = fs::file_size(path, ec);
  if (pages == 0 || Be32(h + 24) != Be32(h + 92) || size >= page_size * pages) return "";
  return "the file is cut: " + std::to_string(size) + " of the " +
         std::to_string(page_size * pages) + " bytes its header announces";
}

class SqliteReader : public Ros2StorageReader {
 public:
  explicit SqliteReader(const std::string& path) : path_(path), cut_(CheckSqliteHeader(path)) {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(cut_.empty() ? path.c_str() : ":memory:", &db,
                                   SQLITE_OPEN_READONLY, nullptr);
    db_.reset(db);
    if (rc != SQLITE_OK) Fail("cannot open");
    if (!cut_.empty()) LoadCutFile();
    const Stmt s = Prepare("SELECT id, name, type, serialization_format FROM topics");
    sqlite3_stmt* q = s.get();
    while (Step(q, "reading its topics")) {
      Ros2Topic t;
      t.id = static_cast<std::uint32_t>(sqlite3_column_int64(q, 0));
      t.name = Text(q, 1);
      t.type = Text(q, 2);
      t.encoding = Text(q, 3);
      topics_[t.id] = t;
    }
  }

  const std::map<std::uint32_t, Ros2Topic>& topics() const override { return topics_; }
  bool complete_topics() const override { return true; }

  std::uint64_t BeginNs() override {
    const Stmt q =
        Prepare(cut_.empty() ? "SELECT MIN(timestamp) FROM messages"
                             : "SELECT timestamp FROM messages NOT INDEXED ORDER BY id LIMIT 1");
    Step(q.get(), "reading its first time");
    return static_cast<std::uint64_t>(std::max<sqlite3_int64>(0, sqlite3_column_int64(q.get(), 0)));
  }

  void Select(const std::vector<std::string>& topics, std::uint64_t start_ns,
              std::uint64_t end_ns) override {
    std::ostringstream sql;
    sql << "SELECT topic_id, timestamp, data FROM messages" << (cut_.empty() ? "" : " NOT INDEXED")
        << " WHERE timestamp >= ?1 AND timestamp <= ?2";
    if (!topics.empty()) {
      std::string ids;
      for (const auto& [id, t] : topics_) {
        for (const std::string& name : topics) {
          if (t.name == name) ids += (ids.empty() ? "" : ",") + std::to_string(id);
        }
      }
      sql << " AND topic_id IN (" << (ids.empty() ? "NULL" : ids) << ")";
    }
    sql << (cut_.empty() ? " ORDER BY timestamp, id" : " ORDER BY id");
    stmt_ = Prepare(sql.str().c_str());
    const auto max = static_cast<std::uint64_t>(std::numeric_limits<sqlite3_int64>::max());
    sqlite3_bind_int64(stmt_.get(), 1, static_cast<sqlite3_int64>(std::min(start_ns, max)));
    sqlite3_bind_int64(stmt_.get(), 2, static_cast<sqlite3_int64>(std::min(end_ns, max)));
  }

  bool Next(Ros2Record* record) override {
    if (!stmt_) Select({}, 0, std::numeric_limits<std::uint64_t>::max());
    sqlite3_stmt* q = stmt_.get();
    if (!Step(q, "reading its messages")) return false;
    record->topic_id = static_cast<std::uint32_t>(sqlite3_column_int64(q, 0));
    record->time_ns = static_cast<std::uint64_t>(sqlite3_column_int64(q, 1));
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(q, 2));
    record->data.assign(blob, blob + sqlite3_column_bytes(q, 2));
    if (!topics_.count(record->topic_id)) {
      throw IoError(IoErrorCode::kCorrupt, "rosbag2 sqlite file '" + path_ + "': a message at " +
                                               std::to_string(record->time_ns) +
                                               " ns of topic id " +
                                               std::to_string(record->topic_id) +
                                               ", which its topics table does not have");
    }
    return true;
  }

 private:
  [[noreturn]] void Fail(const std::string& doing) const {
    const int rc = db_ ? sqlite3_extended_errcode(db_.get()) : SQLITE_CANTOPEN;
    IoErrorCode code = IoErrorCode::kCorrupt;
    if (rc == SQLITE_NOTADB) code = IoErrorCode::kNotABag;
    if (!cut_.empty()) code = IoErrorCode::kTruncated;
    std::string message = "rosbag2 sqlite file '" + path_ + "': " + doing +
                          " failed: " + (db_ ? sqlite3_errmsg(db_.get()) : "out of memory");
    if (!cut_.empty()) message += "; " + cut_;
    if ((rc & 0xff) == SQLITE_ERROR && cut_.empty()) {
      code = IoErrorCode::kNotABag;  // a database, but not rosbag2's tables
      message += " (not a rosbag2 database?)";
    }
    throw IoError(code, message);
  }

  // SQLite trusts the size in the header and finds a cut file malformed before it reads one
  // row. A copy in memory whose header size is invalidated (version-valid-for no longer
  // equals the change counter) is taken at its real size: the rows on whole pages come out,
  // then the error. Only a cut file costs its size in memory.
  void LoadCutFile() {
    std::ifstream in(path_, std::ios::binary | std::ios::ate);
    const auto size = static_cast<sqlite3_int64>(in.tellg());
    auto* buf = static_cast<char*>(sqlite3_malloc64(static_cast<sqlite3_uint64>(size)));
    if (!buf) Fail("loading the cut file");
    in.seekg(0);
    in.read(buf, size);
    buf[92] = static_cast<char>(buf[92] ^ 0xff);
    if (sqlite3_deserialize(db_.get(), "main", reinterpret_cast<unsigned char*>(buf), size, size,
                            SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_READONLY) !=
        SQLITE_OK) {
      Fail("loading the cut file");
    }
  }

  Stmt Prepare(const char* sql) {
    sqlite3_stmt* q = nullptr;
    const int rc = sqlite3_prepare_v2(db_.get(), sql, -1, &q, nullptr);
    Stmt s(q);
    if (rc != SQLITE_OK) Fail("preparing a query");
    return s;
  }

  bool Step(sqlite3_stmt* q, const char* doing) {
    const int rc = sqlite3_step(q);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(doing);
  }

  static std::string Text(sqlite3_stmt* q, int col) {
    const unsigned char* t = sqlite3_column_text(q, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

  std::string path_;
  std::string cut_;
  Db db_;
  Stmt stmt_;
  std::map<std::uint32_t, Ros2Topic> topics_;
};

// rosbag2's metadata.yaml (version 5, as Humble writes it), for the one storage file.
void WriteMetadata(const std::string& dir, const std::string& file,
                   const std::map<std::uint32_t, Ros2Topic>& topics,
                   const std::map<std::uint32_t, std::uint64_t>& counts, std::uint64_t begin,
                   std::uint64_t end) {
  std::uint64_t total = 0;
  for (const auto& c : counts) total += c.second;
  const std::uint64_t duration = total ? end - begin : 0;
  std::ofstream f(dir + "/metadata.yaml");
  f << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
    << "  duration:\n    nanoseconds: " << duration
    << "\n  starting_time:\n    nanoseconds_since_epoch: " << begin
    << "\n  message_count: " << total << "\n  topics_with_message_count:\n";
  for (const auto& [id, t] : topics) {
    f << "    - topic_metadata:\n        name: " << t.name << "\n        type: " << t.type
      << "\n        serialization_format: " << t.encoding
      << "\n        offered_qos_profiles: \"\"\n      message_count: "
      << (counts.count(id) ? counts.at(id) : 0) << "\n";
  }
  f << "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n    - "
    << file << "\n  files:\n    - path: " << file
    << "\n      starting_time:\n        nanoseconds_since_epoch: " << begin
    << "\n      duration:\n        nanoseconds: " << duration << "\n      message_count: " << total
    << "\n";
  if (!f) throw IoError(IoErrorCode::kWriteFailed, "cannot write '" + dir + "/metadata.yaml'");
}

class SqliteWriter : public Ros2StorageWriter {
 public:
  explicit SqliteWriter(const std::string& dir) : dir_(dir) {
    try {
      Open();
    } catch (const IoError&) {
      sqlite3_finalize(insert_);
      sqlite3_close(db_);
      throw;
    }
  }
  ~SqliteWriter() override {
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
  }

 private:
  void Open() {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    file_ = fs::path(dir_).filename().string();
    if (file_.empty()) file_ = fs::path(dir_).parent_path().filename().string();
    file_ += "_0.db3";
    const std::string path = (fs::path(dir_) / file_).string();
    fs::remove(path, ec);
    fs::remove(dir_ + "/metadata.yaml", ec);
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      Fail("cannot create '" + path + "'");
    }
    // One transaction for the whole bag, no rollback journal: a bag is written once.
    Exec(
        "PRAGMA journal_mode=OFF; PRAGMA synchronous=OFF; BEGIN;"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
        "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
        "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    if (sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?,?,?)", -1,
                           &insert_, nullptr) != SQLITE_OK) {
      Fail("preparing the insert");
    }
  }

 public:
  void AddTopic(const Ros2Topic& topic, const std::string&) override {
    sqlite3_stmt* q = nullptr;
    sqlite3_prepare_v2(db_, "INSERT INTO topics VALUES(?,?,?,?,'')", -1, &q, nullptr);
    sqlite3_bind_int64(q, 1, topic.id);
    sqlite3_bind_text(q, 2, topic.name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(q, 3, topic.type.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(q, 4, topic.encoding.c_str(), -1, SQLITE_TRANSIENT);
    const int rc = sqlite3_step(q);
    sqlite3_finalize(q);
    if (rc != SQLITE_DONE) Fail("adding topic " + topic.name);
    topics_[topic.id] = topic;
  }

  void Write(std::uint32_t topic_id, std::uint64_t time_ns,
             const std::vector<std::uint8_t>& data) override {
    sqlite3_bind_int64(insert_, 1, topic_id);
    sqlite3_bind_int64(insert_, 2, static_cast<sqlite3_int64>(time_ns));
    sqlite3_bind_blob(insert_, 3, data.data(), static_cast<int>(data.size()), SQLITE_STATIC);
    const int rc = sqlite3_step(insert_);
    sqlite3_reset(insert_);
    if (rc != SQLITE_DONE) Fail("writing a message");
    begin_ = counts_.empty() ? time_ns : std::min(begin_, time_ns);
    end_ = std::max(end_, time_ns);
    ++counts_[topic_id];
  }

  void Close() override {
    Exec("COMMIT;");
    sqlite3_finalize(insert_);
    insert_ = nullptr;
    if (sqlite3_close(db_) != SQLITE_OK) Fail("closing");
    db_ = nullptr;
    WriteMetadata(dir_, file_, topics_, counts_, begin_, end_);
  }

 private:
  [[noreturn]] void Fail(const std::string& doing) const {
    throw IoError(IoErrorCode::kWriteFailed, "rosbag2 '" + dir_ + "': " + doing + ": " +
                                                 (db_ ? sqlite3_errmsg(db_) : "cannot open"));
  }
  void Exec(const char* sql) {
    if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) Fail("setting up");
  }

  std::string dir_, file_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  std::map<std::uint32_t, Ros2Topic> topics_;
  std::map<std::uint32_t, std::uint64_t> counts_;
  std::uint64_t begin_ = 0, end_ = 0;
};

}  // namespace

std::unique_ptr<Ros2StorageReader> OpenSqliteStorage(const std::string& path) {
  return std::make_unique<SqliteReader>(path);
}

std::unique_ptr<Ros2StorageWriter> CreateSqliteBag(const std::string& dir) {
  return std::make_unique<SqliteWriter>(dir);
}

}  // namespace ealio::io
