// MCAP (https://mcap.dev/spec, major version 0): magic 89 4D 43 41 50 30 0D 0A, then records
// <opcode u8><content length u64><content>, little endian. Read here: Schema (0x03: id u16,
// name, encoding, data), Channel (0x04: id u16, schema_id u16, topic, message_encoding,
// metadata map), Message (0x05: channel_id u16, sequence u32, log_time u64, publish_time u64,
// data = rest) and Chunk (0x06: message_start_time u64, message_end_time u64,
// uncompressed_size u64, uncompressed_crc u32 (CRC-32, 0 = none), compression string ("",
// "zstd", "lz4" frame), records u64-length-prefixed), up to the Footer (0x02). Strings are
// u32 length + UTF-8 bytes. Index and summary records are skipped: the file is read linearly.
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <fstream>
#include <map>

#include "pipeline/core/error.h"
#include "pipeline/ros/bag_reader.h"

namespace rs {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint64_t kMaxRecordBytes = 1ull << 32;  // A bound on one record or chunk (4 GiB).
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kDataEnd = 0x0F
};

// Bounds-checked little-endian reads over one record's content.
class Bytes {
 public:
  Bytes(const uint8_t* data, size_t size, const std::string& file)
      : d_(data), n_(size), file_(file) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, d_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string String() {
    const uint32_t len = Get<uint32_t>();
    Need(len);
    std::string s(reinterpret_cast<const char*>(d_ + pos_), len);
    pos_ += len;
    return s;
  }
  void Skip(uint64_t len) {
    Need(len);
    pos_ += len;
  }
  const uint8_t* here() const { return d_ + pos_; }
  size_t left() const { return n_ - pos_; }

 private:
  void Need(uint64_t len) const {
    if (len > n_ - pos_) throw InputError(file_, 0, "MCAP record truncated");
  }
  const uint8_t* d_;
  size_t n_, pos_ = 0;
  const std::string& file_;
};

std::vector<uint8_t> Decompress(const std::string& file, const std::string& compression,
                                const uint8_t* data, size_t size, uint64_t uncompressed_size) {
  if (uncompressed_size > kMaxRecordBytes) throw InputError(file, 0, "MCAP chunk too large");
  if (compression.empty()) {
    if (size != uncompressed_size) throw InputError(file, 0, "MCAP chunk: size mismatch");
    return std::vector<uint8_t>(data, data + size);
  }
  std::vector<uint8_t> out(uncompressed_size);
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n) || n != uncompressed_size) {
      throw InputError(file, 0,
                       std::string("MCAP chunk: zstd: ") +
                           (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "size mismatch"));
    }
    return out;
  }
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION);
    size_t out_pos = 0, in_pos = 0, hint = 1;
    while (hint != 0 && in_pos < size) {
      size_t out_n = out.size() - out_pos, in_n = size - in_pos;
      hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, data + in_pos, &in_n, nullptr);
      if (LZ4F_isError(hint)) {
        LZ4F_freeDecompressionContext(ctx);
        throw InputError(file, 0, std::string("MCAP chunk: lz4: ") + LZ4F_getErrorName(hint));
      }
      out_pos += out_n;
      in_pos += in_n;
      if (out_n == 0 && in_n == 0) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (out_pos != uncompressed_size) throw InputError(file, 0, "MCAP chunk: lz4 size mismatch");
    return out;
  }
  throw InputError(file, 0, "MCAP chunk compression '" + compression + "' is not read");
}

class McapBag : public BagReader {
 public:
  explicit McapBag(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    uint8_t magic[8] = {};
    if (!in.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, kMagic, 8) != 0) {
      throw InputError(path, 0, "not an MCAP file (bad magic)");
    }
  }
  Wire wire() const override { return Wire::kCdr; }
  std::vector<BagTopic> Topics() const override {
    std::map<std::string, BagTopic> by_name;
    for (const auto& [id, c] : channels_) by_name.emplace(c.topic.name, c.topic);
    std::vector<BagTopic> out;
    for (const auto& [name, t] : by_name) out.push_back(t);
    return out;
  }
  void Read(const std::set<std::string>& topics,
            const std::function<void(const BagMessage&)>& on_message) override {
    std::ifstream in(path_, std::ios::binary);
    in.seekg(8);
    std::vector<uint8_t> content;
    while (true) {
      uint8_t op = 0;
      uint64_t len = 0;
      if (!in.read(reinterpret_cast<char*>(&op), 1) || !in.read(reinterpret_cast<char*>(&len), 8)) {
        throw InputError(path_, 0, "MCAP file ends without a Footer record (truncated?)");
      }
      if (len > kMaxRecordBytes) throw InputError(path_, 0, "MCAP record length too large");
      content.resize(len);
      if (!in.read(reinterpret_cast<char*>(content.data()), static_cast<std::streamsize>(len))) {
        throw InputError(path_, 0, "MCAP record truncated");
      }
      if (op == kFooter) return;
      Record(op, content.data(), content.size(), topics, on_message);
    }
  }

 private:
  struct Channel {
    BagTopic topic;
    bool cdr = false;
  };

  void Record(uint8_t op, const uint8_t* data, size_t size, const std::set<std::string>& topics,
              const std::function<void(const BagMessage&)>& on_message) {
    Bytes b(data, size, path_);
    if (op == kSchema) {
      const uint16_t id = b.Get<uint16_t>();
      schemas_[id] = NormalizeRosType(b.String());
    } else if (op == kChannel) {
      const uint16_t id = b.Get<uint16_t>();
      const uint16_t schema_id = b.Get<uint16_t>();
      Channel c;
      c.topic.name = b.String();
      const std::string encoding = b.String();
      c.cdr = encoding == "cdr";
      const auto s = schemas_.find(schema_id);
      c.topic.type = s != schemas_.end() ? s->second : "";
      channels_[id] = c;
    } else if (op == kMessage) {
      const uint16_t channel = b.Get<uint16_t>();
      b.Get<uint32_t>();  // sequence
      const uint64_t log_time = b.Get<uint64_t>();
      b.Get<uint64_t>();  // publish_time
      const auto c = channels_.find(channel);
      if (c == channels_.end()) {
        throw InputError(path_, 0, "MCAP message on unknown channel " + std::to_string(channel));
      }
      if (topics.count(c->second.topic.name) == 0) return;
      if (!c->second.cdr) {
        throw InputError(path_, 0,
                         "topic '" + c->second.topic.name +
                             "': message encoding is not cdr (only ROS 2 CDR is read)");
      }
      on_message({&c->second.topic, static_cast<int64_t>(log_time), b.here(), b.left()});
    } else if (op == kChunk) {
      b.Get<uint64_t>();
      b.Get<uint64_t>();
      const uint64_t uncompressed_size = b.Get<uint64_t>();
      const uint32_t crc = b.Get<uint32_t>();
      const std::string compression = b.String();
      const uint64_t records_len = b.Get<uint64_t>();
      const uint8_t* records = b.here();
      b.Skip(records_len);
      const std::vector<uint8_t> raw =
          Decompress(path_, compression, records, records_len, uncompressed_size);
      if (crc != 0 && crc32(0L, raw.data(), static_cast<uInt>(raw.size())) != crc) {
        throw InputError(path_, 0, "MCAP chunk: CRC mismatch");
      }
      Bytes r(raw.data(), raw.size(), path_);
      while (r.left() > 0) {
        const uint8_t inner = r.Get<uint8_t>();
        const uint64_t len = r.Get<uint64_t>();
        const uint8_t* at = r.here();
        r.Skip(len);
        Record(inner, at, len, topics, on_message);
      }
    }
  }

  std::string path_;
  std::map<uint16_t, std::string> schemas_;
  std::map<uint16_t, Channel> channels_;
};

void PutString(std::vector<uint8_t>& out, const std::string& s);
template <typename T>
void Put(std::vector<uint8_t>& out, T v) {
  const size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}
void PutString(std::vector<uint8_t>& out, const std::string& s) {
  Put<uint32_t>(out, static_cast<uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}
void PutRecord(std::vector<uint8_t>& out, uint8_t op, const std::vector<uint8_t>& content) {
  Put<uint8_t>(out, op);
  Put<uint64_t>(out, content.size());
  out.insert(out.end(), content.begin(), content.end());
}

class McapStorage : public Rosbag2Writer::Storage {
 public:
  McapStorage(const std::string& path, const std::string& compression)
      : path_(path), compression_(compression), out_(path, std::ios::binary | std::ios::trunc) {
    if (compression != "" && compression != "zstd" && compression != "lz4") {
      throw std::invalid_argument("MCAP compression must be '', zstd or lz4");
    }
    if (!out_) throw std::runtime_error(path + ": cannot write");
    std::vector<uint8_t> bytes(kMagic, kMagic + 8), header;
    PutString(header, "ros2");
    PutString(header, "radioslam");
    PutRecord(bytes, kHeader, header);
    Emit(bytes);
  }
  void AddTopic(int id, const std::string& name, const std::string& type) override {
    std::vector<uint8_t> bytes, schema, channel;
    Put<uint16_t>(schema, static_cast<uint16_t>(id));
    PutString(schema, type);
    PutString(schema, "ros2msg");
    PutString(schema, "");  // No message definition text.
    PutRecord(bytes, kSchema, schema);
    Put<uint16_t>(channel, static_cast<uint16_t>(id));
    Put<uint16_t>(channel, static_cast<uint16_t>(id));
    PutString(channel, name);
    PutString(channel, "cdr");
    Put<uint32_t>(channel, 0);  // Empty metadata map.
    PutRecord(bytes, kChannel, channel);
    Emit(bytes);
  }
  void Write(int id, int64_t record_time_ns, const std::vector<uint8_t>& data) override {
    std::vector<uint8_t> m;
    Put<uint16_t>(m, static_cast<uint16_t>(id));
    Put<uint32_t>(m, sequence_++);
    Put<uint64_t>(m, static_cast<uint64_t>(record_time_ns));
    Put<uint64_t>(m, static_cast<uint64_t>(record_time_ns));
    m.insert(m.end(), data.begin(), data.end());
    if (chunk_.empty() || record_time_ns < start_ns_) start_ns_ = record_time_ns;
    if (chunk_.empty() || record_time_ns > end_ns_) end_ns_ = record_time_ns;
    PutRecord(chunk_, kMessage, m);
    if (chunk_.size() >= (1u << 20)) Flush();
  }
  void Close() override {
    Flush();
    std::vector<uint8_t> bytes, data_end, footer;
    Put<uint32_t>(data_end, 0);  // No data section CRC.
    PutRecord(bytes, kDataEnd, data_end);
    Put<uint64_t>(footer, 0);  // No summary section.
    Put<uint64_t>(footer, 0);
    Put<uint32_t>(footer, 0);
    PutRecord(bytes, kFooter, footer);
    bytes.insert(bytes.end(), kMagic, kMagic + 8);
    Emit(bytes);
    out_.close();
    if (!out_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  void Flush() {
    if (chunk_.empty()) return;
    std::vector<uint8_t> packed = Compress(chunk_);
    std::vector<uint8_t> c, bytes;
    Put<uint64_t>(c, static_cast<uint64_t>(start_ns_));
    Put<uint64_t>(c, static_cast<uint64_t>(end_ns_));
    Put<uint64_t>(c, chunk_.size());
    Put<uint32_t>(
        c, static_cast<uint32_t>(crc32(0L, chunk_.data(), static_cast<uInt>(chunk_.size()))));
    PutString(c, compression_);
    Put<uint64_t>(c, packed.size());
    c.insert(c.end(), packed.begin(), packed.end());
    PutRecord(bytes, kChunk, c);
    Emit(bytes);
    chunk_.clear();
  }
  std::vector<uint8_t> Compress(const std::vector<uint8_t>& raw) const {
    if (compression_.empty()) return raw;
    std::vector<uint8_t> out;
    if (compression_ == "zstd") {
      out.resize(ZSTD_compressBound(raw.size()));
      const size_t n = ZSTD_compress(out.data(), out.size(), raw.data(), raw.size(), 3);
      if (ZSTD_isError(n)) throw std::runtime_error("zstd compression failed");
      out.resize(n);
    } else {
      out.resize(LZ4F_compressFrameBound(raw.size(), nullptr));
      const size_t n = LZ4F_compressFrame(out.data(), out.size(), raw.data(), raw.size(), nullptr);
      if (LZ4F_isError(n)) throw std::runtime_error("lz4 compression failed");
      out.resize(n);
    }
    return out;
  }
  void Emit(const std::vector<uint8_t>& bytes) {
    out_.write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
  }

  std::string path_, compression_;
  std::ofstream out_;
  std::vector<uint8_t> chunk_;
  int64_t start_ns_ = 0, end_ns_ = 0;
  uint32_t sequence_ = 0;
};

}  // namespace

std::unique_ptr<BagReader> OpenMcap(const std::string& path) {
  return std::make_unique<McapBag>(path);
}

std::unique_ptr<Rosbag2Writer::Storage> CreateMcapStorage(const std::string& path,
                                                          const std::string& compression) {
  return std::make_unique<McapStorage>(path, compression);
}

}  // namespace rs
