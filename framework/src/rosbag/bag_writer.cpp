#include "lvo/rosbag/bag_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "lvo/errors.hpp"

namespace lvo::rosbag {

namespace {
constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
/// rosbag pads the file header so that header_len + data_len == 4096 (fixed size: rewritten at close).
constexpr std::size_t kFileHeaderLength = 4096;
}  // namespace

BagWriter::BagWriter(std::string path, Compression compression, std::size_t chunk_threshold_bytes)
    : path_(std::move(path)), tmp_path_(path_ + ".tmp"), compression_(compression), threshold_(chunk_threshold_bytes) {
  out_.open(tmp_path_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(tmp_path_ + ": cannot create the bag file");
  out_.write(kMagic.data(), static_cast<std::streamsize>(kMagic.size()));
  pos_ = kMagic.size();
  write_file_header(0);
}

BagWriter::~BagWriter() {
  if (!closed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
  }
}

FieldMap BagWriter::file_header_fields(uint64_t index_pos, uint32_t conns, uint32_t chunks) {
  FieldMap h;
  h.add("op", field_u8(static_cast<uint8_t>(Op::BagHeader)));
  h.add("index_pos", field_u64(index_pos));
  h.add("conn_count", field_u32(conns));
  h.add("chunk_count", field_u32(chunks));
  return h;
}

void BagWriter::write_file_header(uint64_t index_pos) {
  const FieldMap h = file_header_fields(index_pos, static_cast<uint32_t>(conns_.size()), static_cast<uint32_t>(chunk_infos_.size()));
  const std::size_t header_len = h.serialize().size();
  std::string rec;
  append_record(rec, h, std::string(kFileHeaderLength - header_len, ' '));
  out_.seekp(static_cast<std::streamoff>(kMagic.size()));
  out_.write(rec.data(), static_cast<std::streamsize>(rec.size()));
  if (index_pos == 0) pos_ = kMagic.size() + rec.size();
  out_.seekp(static_cast<std::streamoff>(pos_));
}

uint32_t BagWriter::add_connection(std::string topic, std::string type, std::string md5sum, std::string message_definition,
                                   bool latching) {
  Conn c;
  c.id = static_cast<uint32_t>(conns_.size());
  c.topic = topic;
  c.body.add("topic", std::move(topic));
  c.body.add("type", std::move(type));
  c.body.add("md5sum", std::move(md5sum));
  c.body.add("message_definition", std::move(message_definition));
  c.body.add("callerid", "/lvo_convert");
  c.body.add("latching", latching ? "1" : "0");
  conns_.push_back(std::move(c));
  return conns_.back().id;
}

std::string BagWriter::connection_record(const Conn& c) {
  FieldMap h;
  h.add("op", field_u8(static_cast<uint8_t>(Op::Connection)));
  h.add("conn", field_u32(c.id));
  h.add("topic", c.topic);
  std::string rec;
  append_record(rec, h, c.body.serialize());
  return rec;
}

void BagWriter::write(uint32_t connection, RosTime time, std::string_view serialized) {
  if (connection >= conns_.size()) throw std::logic_error("BagWriter::write: unknown connection id");
  Conn& c = conns_[connection];
  if (!c.written_in_chunk) {
    chunk_ += connection_record(c);
    c.written_in_chunk = true;
  }
  FieldMap h;
  h.add("op", field_u8(static_cast<uint8_t>(Op::MessageData)));
  h.add("conn", field_u32(connection));
  h.add("time", field_time(time));
  chunk_index_[connection].emplace_back(time, static_cast<uint32_t>(chunk_.size()));
  append_record(chunk_, h, serialized);
  if (!chunk_has_messages_ || time < chunk_start_) chunk_start_ = time;
  if (!chunk_has_messages_ || chunk_end_ < time) chunk_end_ = time;
  chunk_has_messages_ = true;
  if (chunk_.size() >= threshold_) flush_chunk();
}

void BagWriter::flush_chunk() {
  if (!chunk_has_messages_) return;
  ChunkMeta meta{pos_, chunk_start_, chunk_end_, {}};
  const std::string payload = compress_chunk(compression_, chunk_);
  FieldMap h;
  h.add("op", field_u8(static_cast<uint8_t>(Op::Chunk)));
  h.add("compression", to_string(compression_));
  h.add("size", field_u32(static_cast<uint32_t>(chunk_.size())));
  std::string rec;
  append_record(rec, h, payload);
  for (auto& [conn, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    FieldMap ih;
    ih.add("op", field_u8(static_cast<uint8_t>(Op::IndexData)));
    ih.add("ver", field_u32(1));
    ih.add("conn", field_u32(conn));
    ih.add("count", field_u32(static_cast<uint32_t>(entries.size())));
    std::string data;
    for (const auto& [t, offset] : entries) {
      put_u32(data, t.sec);
      put_u32(data, t.nsec);
      put_u32(data, offset);
    }
    append_record(rec, ih, data);
    meta.counts[conn] = static_cast<uint32_t>(entries.size());
  }
  out_.write(rec.data(), static_cast<std::streamsize>(rec.size()));
  pos_ += rec.size();
  chunk_infos_.push_back(std::move(meta));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void BagWriter::close() {
  if (closed_) return;
  flush_chunk();
  const uint64_t index_pos = pos_;
  std::string rec;
  for (const Conn& c : conns_) rec += connection_record(c);
  for (const ChunkMeta& m : chunk_infos_) {
    FieldMap h;
    h.add("op", field_u8(static_cast<uint8_t>(Op::ChunkInfo)));
    h.add("ver", field_u32(1));
    h.add("chunk_pos", field_u64(m.pos));
    h.add("start_time", field_time(m.start));
    h.add("end_time", field_time(m.end));
    h.add("count", field_u32(static_cast<uint32_t>(m.counts.size())));
    std::string data;
    for (const auto& [conn, count] : m.counts) {
      put_u32(data, conn);
      put_u32(data, count);
    }
    append_record(rec, h, data);
  }
  out_.write(rec.data(), static_cast<std::streamsize>(rec.size()));
  pos_ += rec.size();
  write_file_header(index_pos);
  out_.close();
  if (!out_) throw InputError(tmp_path_ + ": write failed (disk full?)");
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) throw InputError(path_ + ": cannot rename the finished bag into place: " + ec.message());
  closed_ = true;
}

}  // namespace lvo::rosbag
