// ROS 2 bags: metadata.yaml (rosbag2_storage/bag_metadata.hpp, keys under
// rosbag2_bagfile_information) and the sqlite3 storage (rosbag2_storage_sqlite3): table
// topics(id, name, type, serialization_format, offered_qos_profiles) and table
// messages(id, topic_id, timestamp [ns], data [CDR blob]).
#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/ros/bag_reader.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

class SqliteDb {
 public:
  SqliteDb(const std::string& path, bool write) : path_(path) {
    const int flags = write ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      const std::string msg = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      db_ = nullptr;
      throw InputError(path, 0, "cannot open sqlite3 bag: " + msg);
    }
  }
  ~SqliteDb() { sqlite3_close(db_); }
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;

  sqlite3_stmt* Prepare(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) Fail(sql);
    return stmt;
  }
  void Exec(const std::string& sql) {
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) Fail(sql);
  }
  [[noreturn]] void Fail(const std::string& what) {
    throw InputError(path_, 0, "sqlite3: " + std::string(sqlite3_errmsg(db_)) + " (" + what + ")");
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

struct Stmt {  // Finalizes a statement on every path.
  explicit Stmt(sqlite3_stmt* s) : stmt(s) {}
  ~Stmt() { sqlite3_finalize(stmt); }
  sqlite3_stmt* stmt;
};

std::string Text(sqlite3_stmt* stmt, int column) {
  const unsigned char* t = sqlite3_column_text(stmt, column);
  return t == nullptr ? "" : reinterpret_cast<const char*>(t);
}

class SqliteBag : public BagReader {
 public:
  explicit SqliteBag(const std::string& path) : path_(path), db_(path, false) {
    Stmt s(db_.Prepare("SELECT id, name, type, serialization_format FROM topics"));
    int rc;
    while ((rc = sqlite3_step(s.stmt)) == SQLITE_ROW) {
      const std::string format = Text(s.stmt, 3);
      const std::string name = Text(s.stmt, 1);
      if (format != "cdr") {
        throw InputError(
            path, 0,
            "topic '" + name + "': serialization_format '" + format + "', only cdr is read");
      }
      topics_[sqlite3_column_int64(s.stmt, 0)] = {name, NormalizeRosType(Text(s.stmt, 2))};
    }
    if (rc != SQLITE_DONE) db_.Fail("reading topics");
  }
  Wire wire() const override { return Wire::kCdr; }
  std::vector<BagTopic> Topics() const override {
    std::vector<BagTopic> out;
    for (const auto& [id, t] : topics_) out.push_back(t);
    return out;
  }
  void Read(const std::set<std::string>& topics,
            const std::function<void(const BagMessage&)>& on_message) override {
    std::string ids;
    for (const auto& [id, t] : topics_) {
      if (topics.count(t.name) > 0) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    }
    if (ids.empty()) return;
    Stmt s(db_.Prepare("SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids +
                       ") ORDER BY timestamp, id"));
    int rc;
    while ((rc = sqlite3_step(s.stmt)) == SQLITE_ROW) {
      BagMessage m;
      m.topic = &topics_.at(sqlite3_column_int64(s.stmt, 0));
      m.record_time_ns = sqlite3_column_int64(s.stmt, 1);
      m.data = static_cast<const uint8_t*>(sqlite3_column_blob(s.stmt, 2));
      m.size = static_cast<size_t>(sqlite3_column_bytes(s.stmt, 2));
      on_message(m);
    }
    if (rc != SQLITE_DONE) db_.Fail("reading messages");
  }

 private:
  std::string path_;
  SqliteDb db_;
  std::map<long long, BagTopic> topics_;
};

// A bag of several storage files, read one after the other.
class MultiFileBag : public BagReader {
 public:
  explicit MultiFileBag(std::vector<std::unique_ptr<BagReader>> files) : files_(std::move(files)) {}
  Wire wire() const override { return Wire::kCdr; }
  std::vector<BagTopic> Topics() const override {
    std::map<std::string, BagTopic> all;
    for (const auto& f : files_) {
      for (const BagTopic& t : f->Topics()) all.emplace(t.name, t);
    }
    std::vector<BagTopic> out;
    for (const auto& [name, t] : all) out.push_back(t);
    return out;
  }
  void Read(const std::set<std::string>& topics,
            const std::function<void(const BagMessage&)>& on_message) override {
    for (const auto& f : files_) f->Read(topics, on_message);
  }

 private:
  std::vector<std::unique_ptr<BagReader>> files_;
};

std::unique_ptr<BagReader> OpenStorageFile(const std::string& path, const std::string& storage) {
  if (!fs::is_regular_file(path)) throw InputError(path, 0, "bag storage file not found");
  if (storage == "sqlite3") return std::make_unique<SqliteBag>(path);
  if (storage == "mcap") return OpenMcap(path);
  throw InputError(path, 0, "storage '" + storage + "' is not read (sqlite3 and mcap are)");
}

std::unique_ptr<BagReader> OpenMetadata(const std::string& metadata_path) {
  YAML::Node info;
  try {
    info = YAML::LoadFile(metadata_path)["rosbag2_bagfile_information"];
  } catch (const YAML::Exception& e) {
    throw InputError(metadata_path, e.mark.line + 1, std::string("bad YAML: ") + e.what());
  }
  if (!info || !info.IsMap()) {
    throw InputError(metadata_path, 0, "no rosbag2_bagfile_information: not a rosbag2 bag");
  }
  const std::string storage = info["storage_identifier"].as<std::string>("");
  const std::string compression = info["compression_format"].as<std::string>("");
  if (!compression.empty()) {
    throw InputError(metadata_path, 0,
                     "compression_format '" + compression +
                         "': bag-level compression is not read; decompress the bag with "
                         "`ros2 bag convert` first (MCAP chunk compression is read)");
  }
  const YAML::Node files = info["relative_file_paths"];
  if (!files || !files.IsSequence() || files.size() == 0) {
    throw InputError(metadata_path, 0, "relative_file_paths: no storage files listed");
  }
  const fs::path dir = fs::path(metadata_path).parent_path();
  std::vector<std::unique_ptr<BagReader>> readers;
  for (const YAML::Node& f : files) {
    readers.push_back(OpenStorageFile((dir / f.as<std::string>()).string(), storage));
  }
  if (readers.size() == 1) return std::move(readers[0]);
  return std::make_unique<MultiFileBag>(std::move(readers));
}

class SqliteStorage : public Rosbag2Writer::Storage {
 public:
  explicit SqliteStorage(const std::string& path) : db_(path, true) {
    db_.Exec(
        "PRAGMA journal_mode=MEMORY; PRAGMA synchronous=OFF; BEGIN TRANSACTION;"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
        " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
        " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    insert_ = db_.Prepare("INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)");
  }
  ~SqliteStorage() override { sqlite3_finalize(insert_); }
  void AddTopic(int id, const std::string& name, const std::string& type) override {
    Stmt s(db_.Prepare(
        "INSERT INTO topics (id, name, type, serialization_format, offered_qos_profiles) "
        "VALUES (?, ?, ?, 'cdr', '')"));
    sqlite3_bind_int(s.stmt, 1, id);
    sqlite3_bind_text(s.stmt, 2, name.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_text(s.stmt, 3, type.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(s.stmt) != SQLITE_DONE) db_.Fail("insert topic");
  }
  void Write(int id, int64_t record_time_ns, const std::vector<uint8_t>& data) override {
    sqlite3_reset(insert_);
    sqlite3_bind_int(insert_, 1, id);
    sqlite3_bind_int64(insert_, 2, record_time_ns);
    sqlite3_bind_blob(insert_, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    if (sqlite3_step(insert_) != SQLITE_DONE) db_.Fail("insert message");
  }
  void Close() override { db_.Exec("COMMIT;"); }

 private:
  SqliteDb db_;
  sqlite3_stmt* insert_ = nullptr;
};

}  // namespace

bool IsRosbag2Path(const std::string& path) {
  if (fs::is_directory(path)) return fs::exists(fs::path(path) / "metadata.yaml");
  return EndsWith(path, "metadata.yaml") || EndsWith(path, ".db3") || EndsWith(path, ".mcap");
}

std::unique_ptr<BagReader> OpenRosbag2(const std::string& path) {
  if (fs::is_directory(path)) {
    const std::string metadata = (fs::path(path) / "metadata.yaml").string();
    if (!fs::exists(metadata)) {
      throw InputError(path, 0, "directory without metadata.yaml: not a rosbag2 bag");
    }
    return OpenMetadata(metadata);
  }
  if (EndsWith(path, "metadata.yaml")) return OpenMetadata(path);
  return OpenStorageFile(path, EndsWith(path, ".mcap") ? "mcap" : "sqlite3");
}

std::unique_ptr<BagReader> OpenBag(const std::string& path) {
  if (IsRosbag2Path(path)) return OpenRosbag2(path);
  if (fs::is_directory(path)) {
    throw InputError(path, 0,
                     "a directory without metadata.yaml: neither a ROS 2 bag nor a ROS 1 .bag");
  }
  return OpenRosbag1(path);
}

Rosbag2Writer::Rosbag2Writer(const std::string& dir, const std::string& storage,
                             const std::string& compression)
    : dir_(dir), storage_id_(storage) {
  fs::create_directories(dir);
  const std::string stem = fs::path(dir).filename().string();
  if (storage == "sqlite3") {
    if (!compression.empty()) throw std::invalid_argument("sqlite3 storage: no compression");
    file_ = stem + "_0.db3";
    fs::remove(fs::path(dir) / file_);
    storage_ = std::make_unique<SqliteStorage>((fs::path(dir) / file_).string());
  } else if (storage == "mcap") {
    file_ = stem + "_0.mcap";
    storage_ = CreateMcapStorage((fs::path(dir) / file_).string(), compression);
  } else {
    throw std::invalid_argument("Rosbag2Writer: storage must be sqlite3 or mcap");
  }
}

Rosbag2Writer::~Rosbag2Writer() = default;

void Rosbag2Writer::AddTopic(const std::string& name, const std::string& ros2_type) {
  topics_.emplace_back(name, ros2_type);
  counts_.push_back(0);
  storage_->AddTopic(static_cast<int>(topics_.size()), name, ros2_type);
}

void Rosbag2Writer::Write(const std::string& topic, int64_t record_time_ns,
                          const std::vector<uint8_t>& cdr) {
  for (size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].first != topic) continue;
    storage_->Write(static_cast<int>(i + 1), record_time_ns, cdr);
    const bool first =
        std::all_of(counts_.begin(), counts_.end(), [](long long n) { return n == 0; });
    if (first || record_time_ns < first_ns_) first_ns_ = record_time_ns;
    if (first || record_time_ns > last_ns_) last_ns_ = record_time_ns;
    ++counts_[i];
    return;
  }
  throw std::invalid_argument("Rosbag2Writer: topic '" + topic + "' was not added");
}

void Rosbag2Writer::Close() {
  if (closed_) return;
  closed_ = true;
  storage_->Close();
  YAML::Emitter y;
  long long total = 0;
  for (long long n : counts_) total += n;
  y << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value
    << YAML::BeginMap;
  y << YAML::Key << "version" << YAML::Value << 5;
  y << YAML::Key << "storage_identifier" << YAML::Value << storage_id_;
  y << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
    << YAML::Value << (last_ns_ - first_ns_) << YAML::EndMap;
  y << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
    << "nanoseconds_since_epoch" << YAML::Value << first_ns_ << YAML::EndMap;
  y << YAML::Key << "message_count" << YAML::Value << total;
  y << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (size_t i = 0; i < topics_.size(); ++i) {
    y << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "name" << YAML::Value << topics_[i].first;
    y << YAML::Key << "type" << YAML::Value << topics_[i].second;
    y << YAML::Key << "serialization_format" << YAML::Value << "cdr";
    y << YAML::Key << "offered_qos_profiles" << YAML::Value << "";
    y << YAML::EndMap << YAML::Key << "message_count" << YAML::Value << counts_[i] << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "compression_format" << YAML::Value << "";
  y << YAML::Key << "compression_mode" << YAML::Value << "";
  y << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq << file_ << YAML::EndSeq;
  y << YAML::EndMap << YAML::EndMap;
  WriteTextAtomically((fs::path(dir_) / "metadata.yaml").string(), std::string(y.c_str()) + "\n");
}

}  // namespace rs
