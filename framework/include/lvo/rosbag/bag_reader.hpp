#pragma once
// ROS1 bag v2.0 reader without ROS (FORMATS.md 1.1-1.5). Indexed bags are iterated through the
// CHUNK_INFO and INDEX_DATA records (only chunks holding a selected connection are read and
// decompressed); bags whose index is missing or unreadable (never closed, cut short) are read
// sequentially from the first record after the file header, with a warning, and end at the first
// record that runs past the end of the file. Every length is checked against the file size.
#include <cstdint>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lvo/rosbag/bag_record.hpp"
#include "lvo/rosbag/chunk_codec.hpp"

namespace lvo::rosbag {

struct Connection {
  uint32_t id = 0;
  std::string topic, type, md5sum, message_definition;
};

struct ChunkInfo {
  uint64_t chunk_pos = 0;
  RosTime start_time, end_time;
  std::vector<std::pair<uint32_t, uint32_t>> message_counts;  ///< (connection id, messages)
};

/// One message; `data` points into the reader's chunk buffer and is valid until the next call.
struct BagMessage {
  uint32_t connection = 0;
  RosTime time;  ///< record (receive) time, not header.stamp
  std::span<const uint8_t> data;
  uint64_t chunk_pos = 0;       ///< file offset of the chunk holding it
  uint32_t offset_in_chunk = 0;
};

struct BagReaderOptions {
  /// Largest uncompressed chunk accepted (a corrupt 'size' field must not allocate gigabytes).
  uint64_t max_chunk_bytes = 1ull << 29;
};

struct BagReadStats {
  uint64_t chunks_read = 0;
  uint64_t chunk_bytes_compressed = 0;
  uint64_t chunk_bytes_uncompressed = 0;
  uint64_t messages = 0;
};

class BagReader {
 public:
  /// Opens the bag and reads its index (or, for an unindexed bag, pre-scans it for connections).
  /// Throws InputError naming the file, byte offset and what was expected.
  explicit BagReader(std::string path, BagReaderOptions options = {});

  const std::string& path() const { return path_; }
  bool indexed() const { return indexed_; }
  const std::vector<Connection>& connections() const { return connections_; }
  const std::vector<ChunkInfo>& chunk_infos() const { return chunk_infos_; }
  const Connection* connection(uint32_t id) const;
  /// Connection ids whose topic equals `topic` (a leading '/' is ignored on both sides).
  std::vector<uint32_t> connections_on_topic(std::string_view topic) const;
  /// Messages per connection from the chunk infos (0 for an unindexed bag).
  uint64_t message_count(uint32_t connection_id) const;

  /// Restarts iteration over the messages of these connections, in time order.
  void select(std::vector<uint32_t> connection_ids);
  /// Next selected message, or nullopt at the end. Throws InputError on a corrupt chunk/record.
  std::optional<BagMessage> next();

  const BagReadStats& stats() const { return stats_; }
  /// File offset of the first record after the file header.
  uint64_t first_record_pos() const { return first_record_pos_; }
  uint64_t file_size() const { return file_size_; }

 private:
  struct IndexEntry {
    RosTime time;
    uint32_t offset = 0;
    uint32_t connection = 0;
  };
  /// Reads the whole record at `pos` into `buffer`; nullopt if it runs past the end of the file.
  std::optional<Record> read_file_record(uint64_t pos, std::vector<uint8_t>& buffer);
  Record require_file_record(uint64_t pos, std::vector<uint8_t>& buffer, const char* what);
  void read_header();
  void read_index();
  void scan_unindexed_connections();
  void add_connection(const Record& r);
  void load_chunk(const Record& chunk_record);
  bool wanted(uint32_t id) const;
  std::optional<BagMessage> next_indexed();
  std::optional<BagMessage> next_sequential();
  std::optional<BagMessage> message_at(uint32_t offset, uint32_t expected_connection);
  std::string chunk_where() const;

  std::string path_;
  BagReaderOptions options_;
  std::ifstream in_;
  uint64_t file_size_ = 0;
  uint64_t index_pos_ = 0;
  uint32_t conn_count_ = 0, chunk_count_ = 0;
  uint64_t first_record_pos_ = 0;
  bool indexed_ = false;
  std::vector<Connection> connections_;
  std::vector<ChunkInfo> chunk_infos_;

  std::vector<uint32_t> selected_;
  std::vector<const ChunkInfo*> planned_chunks_;  ///< indexed mode
  std::size_t next_chunk_ = 0;
  std::vector<IndexEntry> entries_;               ///< of the loaded chunk (indexed mode)
  std::size_t next_entry_ = 0;
  uint64_t seq_pos_ = 0;                          ///< sequential mode: next file record
  bool seq_in_chunk_ = false;
  std::size_t seq_chunk_offset_ = 0;
  bool seq_done_ = false;

  std::vector<uint8_t> record_buf_;
  std::vector<uint8_t> chunk_buf_;
  uint64_t chunk_pos_ = 0;
  BagReadStats stats_;
};

/// True when the file starts with the bag v2.0 magic line.
bool has_bag_magic(const uint8_t* bytes, std::size_t size);

}  // namespace lvo::rosbag
