#include "lvo/rosbag/bag_reader.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "lvo/errors.hpp"

namespace lvo::rosbag {

namespace {
constexpr std::string_view kMagic = "#ROSBAG V2.0\n";

std::string_view strip_slash(std::string_view t) { return !t.empty() && t.front() == '/' ? t.substr(1) : t; }
}  // namespace

bool has_bag_magic(const uint8_t* bytes, std::size_t size) {
  return size >= kMagic.size() && std::memcmp(bytes, kMagic.data(), kMagic.size()) == 0;
}

BagReader::BagReader(std::string path, BagReaderOptions options) : path_(std::move(path)), options_(options) {
  in_.open(path_, std::ios::binary);
  if (!in_) throw InputError(path_ + ": cannot open bag for reading");
  std::error_code ec;
  file_size_ = std::filesystem::file_size(path_, ec);
  if (ec) throw InputError(path_ + ": cannot get the file size: " + ec.message());
  read_header();
  if (index_pos_ == 0) {
    spdlog::warn("{}: bag is unindexed (index_pos = 0: the recorder never closed it); reading it sequentially", path_);
  } else if (index_pos_ < first_record_pos_ || index_pos_ >= file_size_) {
    spdlog::warn("{}: index_pos {} lies outside the file ({} bytes; cut short?); reading it sequentially", path_,
                 index_pos_, file_size_);
  } else {
    try {
      read_index();
      indexed_ = true;
    } catch (const InputError& e) {
      spdlog::warn("{}: unreadable index ({}); reading the bag sequentially", path_, e.what());
      connections_.clear();
      chunk_infos_.clear();
    }
  }
  if (!indexed_) scan_unindexed_connections();
}

std::optional<Record> BagReader::read_file_record(uint64_t pos, std::vector<uint8_t>& buffer) {
  auto read_at = [&](uint64_t at, uint8_t* dst, std::size_t n) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(reinterpret_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n) throw InputError(path_ + ": byte " + std::to_string(at) + ": read failed");
  };
  if (pos > file_size_ || file_size_ - pos < 4) return std::nullopt;
  uint8_t len[4];
  read_at(pos, len, 4);
  const uint64_t header_len = len[0] | (len[1] << 8) | (len[2] << 16) | (static_cast<uint64_t>(len[3]) << 24);
  if (header_len > file_size_ - pos - 4 || file_size_ - pos - 4 - header_len < 4) return std::nullopt;
  read_at(pos + 4 + header_len, len, 4);
  const uint64_t data_len = len[0] | (len[1] << 8) | (len[2] << 16) | (static_cast<uint64_t>(len[3]) << 24);
  const uint64_t total = 8 + header_len + data_len;
  if (total > file_size_ - pos) return std::nullopt;
  buffer.resize(total);
  read_at(pos, buffer.data(), total);
  ByteCursor c(buffer, path_, pos);
  return read_record(c);
}

Record BagReader::require_file_record(uint64_t pos, std::vector<uint8_t>& buffer, const char* what) {
  auto r = read_file_record(pos, buffer);
  if (!r)
    throw InputError(path_ + ": byte " + std::to_string(pos) + ": " + what + " record runs past the end of the file (" +
                     std::to_string(file_size_) + " bytes); the bag is truncated");
  return *r;
}

void BagReader::read_header() {
  uint8_t magic[16] = {};
  in_.read(reinterpret_cast<char*>(magic), sizeof magic);
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (!has_bag_magic(magic, got)) {
    if (got >= 15 && std::memcmp(magic, "#ROSRECORD V", 12) == 0)
      throw InputError(path_ + ": byte 0: bag format version " + std::string(reinterpret_cast<char*>(magic) + 12, 3) +
                       " is not supported (expected '#ROSBAG V2.0')");
    throw InputError(path_ + ": byte 0: not a ROS1 bag (expected the line '#ROSBAG V2.0')");
  }
  const Record h = require_file_record(kMagic.size(), record_buf_, "file header");
  if (h.op != Op::BagHeader)
    throw InputError(path_ + ": byte " + std::to_string(h.offset) + ": expected the file header record (op 3), found op " +
                     std::to_string(static_cast<int>(h.op)));
  if (h.header.has("encryptor"))
    throw InputError(path_ + ": the bag is encrypted (encryptor '" + h.header.string("encryptor") + "'); not supported");
  index_pos_ = h.header.u64("index_pos");
  conn_count_ = h.header.u32("conn_count");
  chunk_count_ = h.header.u32("chunk_count");
  first_record_pos_ = kMagic.size() + record_buf_.size();
}

void BagReader::add_connection(const Record& r) {
  Connection c;
  c.id = r.header.u32("conn");
  c.topic = r.header.string("topic");
  const FieldMap body = FieldMap::parse(ByteCursor(r.data, path_, r.offset), r.offset);
  if (const auto* t = body.find("type")) c.type = *t;
  if (const auto* m = body.find("md5sum")) c.md5sum = *m;
  if (const auto* d = body.find("message_definition")) c.message_definition = *d;
  for (const auto& known : connections_)
    if (known.id == c.id) return;  // written twice: inside its first chunk and in the index
  connections_.push_back(std::move(c));
}

void BagReader::read_index() {
  uint64_t pos = index_pos_;
  for (uint32_t i = 0; i < conn_count_; ++i) {
    const Record r = require_file_record(pos, record_buf_, "CONNECTION");
    if (r.op != Op::Connection)
      throw InputError(path_ + ": byte " + std::to_string(pos) + ": expected CONNECTION record " + std::to_string(i + 1) +
                       " of " + std::to_string(conn_count_) + " (op 7), found op " + std::to_string(static_cast<int>(r.op)));
    add_connection(r);
    pos += record_buf_.size();
  }
  for (uint32_t i = 0; i < chunk_count_; ++i) {
    const Record r = require_file_record(pos, record_buf_, "CHUNK_INFO");
    if (r.op != Op::ChunkInfo)
      throw InputError(path_ + ": byte " + std::to_string(pos) + ": expected CHUNK_INFO record " + std::to_string(i + 1) +
                       " of " + std::to_string(chunk_count_) + " (op 6), found op " + std::to_string(static_cast<int>(r.op)));
    ChunkInfo ci;
    ci.chunk_pos = r.header.u64("chunk_pos");
    ci.start_time = r.header.time("start_time");
    ci.end_time = r.header.time("end_time");
    ByteCursor d(r.data, path_, r.offset);
    const uint32_t count = r.header.u32("count");
    if (count > d.remaining() / 8) d.fail("CHUNK_INFO count " + std::to_string(count) + " exceeds its data");
    for (uint32_t k = 0; k < count; ++k) {
      const uint32_t conn = d.u32("CHUNK_INFO conn");
      ci.message_counts.emplace_back(conn, d.u32("CHUNK_INFO count"));
    }
    if (ci.chunk_pos < first_record_pos_ || ci.chunk_pos >= index_pos_)
      throw InputError(path_ + ": byte " + std::to_string(pos) + ": CHUNK_INFO chunk_pos " + std::to_string(ci.chunk_pos) +
                       " is outside the chunk section");
    chunk_infos_.push_back(std::move(ci));
    pos += record_buf_.size();
  }
}

void BagReader::scan_unindexed_connections() {
  // Topic selection needs every connection up front; they sit inside the chunks here.
  uint64_t pos = first_record_pos_;
  while (auto r = read_file_record(pos, record_buf_)) {
    const uint64_t size = record_buf_.size();
    if (r->op == Op::Connection) {
      add_connection(*r);
    } else if (r->op == Op::Chunk) {
      try {
        load_chunk(*r);
        ByteCursor c(chunk_buf_, chunk_where());
        while (!c.at_end()) {
          const Record inner = read_record(c);
          if (inner.op == Op::Connection) add_connection(inner);
        }
      } catch (const InputError& e) {
        // Iteration reports the damage when it gets there; the messages before it stay readable.
        spdlog::warn("{}: connection scan stops at a damaged chunk: {}", path_, e.what());
        break;
      }
    }
    pos += size;
  }
}

std::string BagReader::chunk_where() const { return path_ + ": chunk at byte " + std::to_string(chunk_pos_) + ", offset"; }

void BagReader::load_chunk(const Record& r) {
  if (r.op != Op::Chunk)
    throw InputError(path_ + ": byte " + std::to_string(r.offset) + ": expected a CHUNK record (op 5), found op " +
                     std::to_string(static_cast<int>(r.op)));
  Compression comp{};
  const std::string name = r.header.string("compression");
  if (!compression_from_string(name, comp))
    throw InputError(path_ + ": byte " + std::to_string(r.offset) + ": chunk compression '" + name +
                     "' is not supported (expected none, bz2 or lz4)");
  const uint32_t size = r.header.u32("size");
  if (size > options_.max_chunk_bytes)
    throw InputError(path_ + ": byte " + std::to_string(r.offset) + ": chunk declares " + std::to_string(size) +
                     " uncompressed bytes, more than the limit of " + std::to_string(options_.max_chunk_bytes));
  chunk_pos_ = r.offset;
  decompress_chunk(comp, r.data, size, chunk_buf_, path_ + ": chunk at byte " + std::to_string(r.offset));
  ++stats_.chunks_read;
  stats_.chunk_bytes_compressed += r.data.size();
  stats_.chunk_bytes_uncompressed += size;
}

const Connection* BagReader::connection(uint32_t id) const {
  for (const auto& c : connections_)
    if (c.id == id) return &c;
  return nullptr;
}

std::vector<uint32_t> BagReader::connections_on_topic(std::string_view topic) const {
  std::vector<uint32_t> ids;
  for (const auto& c : connections_)
    if (strip_slash(c.topic) == strip_slash(topic)) ids.push_back(c.id);
  return ids;
}

uint64_t BagReader::message_count(uint32_t id) const {
  uint64_t n = 0;
  for (const auto& ci : chunk_infos_)
    for (const auto& [conn, count] : ci.message_counts)
      if (conn == id) n += count;
  return n;
}

bool BagReader::wanted(uint32_t id) const { return std::find(selected_.begin(), selected_.end(), id) != selected_.end(); }

void BagReader::select(std::vector<uint32_t> ids) {
  selected_ = std::move(ids);
  planned_chunks_.clear();
  entries_.clear();
  next_chunk_ = next_entry_ = 0;
  seq_pos_ = first_record_pos_;
  seq_in_chunk_ = false;
  seq_done_ = false;
  if (!indexed_) return;
  for (const auto& ci : chunk_infos_)
    for (const auto& [conn, count] : ci.message_counts)
      if (count > 0 && wanted(conn)) {
        planned_chunks_.push_back(&ci);
        break;
      }
  std::stable_sort(planned_chunks_.begin(), planned_chunks_.end(), [](const ChunkInfo* a, const ChunkInfo* b) {
    return a->start_time != b->start_time ? a->start_time < b->start_time : a->chunk_pos < b->chunk_pos;
  });
}

std::optional<BagMessage> BagReader::next() {
  auto m = indexed_ ? next_indexed() : next_sequential();
  if (m) ++stats_.messages;
  return m;
}

std::optional<BagMessage> BagReader::message_at(uint32_t offset, uint32_t expected_connection) {
  if (offset >= chunk_buf_.size())
    throw InputError(chunk_where() + " " + std::to_string(offset) + ": index entry points past the chunk's " +
                     std::to_string(chunk_buf_.size()) + " bytes");
  ByteCursor c(std::span<const uint8_t>(chunk_buf_).subspan(offset), chunk_where(), offset);
  const Record r = read_record(c);
  if (r.op != Op::MessageData)
    throw InputError(chunk_where() + " " + std::to_string(offset) + ": index entry points at op " +
                     std::to_string(static_cast<int>(r.op)) + ", expected a MESSAGE_DATA record (op 2)");
  BagMessage m;
  m.connection = r.header.u32("conn");
  if (m.connection != expected_connection)
    throw InputError(chunk_where() + " " + std::to_string(offset) + ": message of connection " +
                     std::to_string(m.connection) + " where the index says " + std::to_string(expected_connection));
  m.time = r.header.time("time");
  m.data = r.data;
  m.chunk_pos = chunk_pos_;
  m.offset_in_chunk = offset;
  return m;
}

std::optional<BagMessage> BagReader::next_indexed() {
  while (next_entry_ >= entries_.size()) {
    if (next_chunk_ >= planned_chunks_.size()) return std::nullopt;
    const ChunkInfo& ci = *planned_chunks_[next_chunk_++];
    const Record chunk = require_file_record(ci.chunk_pos, record_buf_, "CHUNK");
    uint64_t pos = ci.chunk_pos + record_buf_.size();
    load_chunk(chunk);
    // The INDEX_DATA records of this chunk follow it, one per connection in it.
    entries_.clear();
    next_entry_ = 0;
    std::vector<uint8_t> index_buf;
    for (std::size_t k = 0; k < ci.message_counts.size(); ++k) {
      const Record idx = require_file_record(pos, index_buf, "INDEX_DATA");
      if (idx.op != Op::IndexData)
        throw InputError(path_ + ": byte " + std::to_string(pos) + ": expected INDEX_DATA record (op 4) after the chunk at byte " +
                         std::to_string(ci.chunk_pos) + ", found op " + std::to_string(static_cast<int>(idx.op)));
      pos += index_buf.size();
      const uint32_t conn = idx.header.u32("conn");
      if (!wanted(conn)) continue;
      const uint32_t count = idx.header.u32("count");
      ByteCursor d(idx.data, path_, idx.offset);
      if (count > d.remaining() / 12) d.fail("INDEX_DATA count " + std::to_string(count) + " exceeds its data");
      for (uint32_t e = 0; e < count; ++e) {
        IndexEntry entry;
        entry.time.sec = d.u32("index time.sec");
        entry.time.nsec = d.u32("index time.nsec");
        entry.offset = d.u32("index offset");
        entry.connection = conn;
        entries_.push_back(entry);
      }
    }
    std::stable_sort(entries_.begin(), entries_.end(), [](const IndexEntry& a, const IndexEntry& b) {
      return a.time != b.time ? a.time < b.time : a.offset < b.offset;
    });
  }
  const IndexEntry& e = entries_[next_entry_++];
  return message_at(e.offset, e.connection);
}

std::optional<BagMessage> BagReader::next_sequential() {
  while (!seq_done_) {
    if (seq_in_chunk_) {
      if (seq_chunk_offset_ >= chunk_buf_.size()) {
        seq_in_chunk_ = false;
        continue;
      }
      ByteCursor c(std::span<const uint8_t>(chunk_buf_).subspan(seq_chunk_offset_), chunk_where(), seq_chunk_offset_);
      const auto offset = static_cast<uint32_t>(seq_chunk_offset_);
      const Record r = read_record(c);
      seq_chunk_offset_ += c.position();
      if (r.op == Op::MessageData && wanted(r.header.u32("conn"))) return message_at(offset, r.header.u32("conn"));
      continue;
    }
    auto r = read_file_record(seq_pos_, record_buf_);
    if (!r) {
      if (seq_pos_ < file_size_)
        spdlog::warn("{}: the record at byte {} runs past the end of the file ({} bytes): the bag is truncated; "
                     "stopping after the complete records before it",
                     path_, seq_pos_, file_size_);
      seq_done_ = true;
      break;
    }
    seq_pos_ += record_buf_.size();
    if (r->op == Op::Chunk) {
      load_chunk(*r);
      seq_in_chunk_ = true;
      seq_chunk_offset_ = 0;
    } else if (r->op == Op::MessageData && wanted(r->header.u32("conn"))) {
      // Messages outside chunks do not occur in rosbag's v2.0 output; accept them anyway.
      chunk_buf_.assign(record_buf_.begin(), record_buf_.end());
      chunk_pos_ = r->offset;
      return message_at(0, r->header.u32("conn"));
    }
  }
  return std::nullopt;
}

}  // namespace lvo::rosbag
