#pragma once
// Minimal ROS1 bag v2.0 writer (FORMATS.md 1.6): chunks of ~768 KiB (rosbag's default threshold),
// compressed none/bz2/lz4, INDEX_DATA after each chunk, CONNECTION + CHUNK_INFO records at the
// end and the file header rewritten with index_pos. The file is written to <path>.tmp and
// renamed by close(), so a bag on disk is always complete and indexed.
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "lvo/rosbag/bag_record.hpp"
#include "lvo/rosbag/chunk_codec.hpp"

namespace lvo::rosbag {

class BagWriter {
 public:
  /// Throws InputError if the file cannot be created.
  BagWriter(std::string path, Compression compression, std::size_t chunk_threshold_bytes = 768 * 1024);
  ~BagWriter();  ///< without close(): removes the temporary file
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Registers a topic; the returned id is passed to write(). Latched topics (e.g. metadata)
  /// carry latching=1 in their connection header, as rosbag records them.
  uint32_t add_connection(std::string topic, std::string type, std::string md5sum, std::string message_definition,
                          bool latching = false);
  /// Appends one serialized message with its record time.
  void write(uint32_t connection, RosTime time, std::string_view serialized);
  /// Flushes the last chunk, writes the index, patches the header, renames into place.
  void close();

  uint64_t chunks() const { return chunk_infos_.size(); }

 private:
  struct Conn {
    uint32_t id;
    std::string topic;
    FieldMap body;
    bool written_in_chunk = false;  ///< its CONNECTION record already went into a chunk
  };
  struct ChunkMeta {
    uint64_t pos;
    RosTime start, end;
    std::map<uint32_t, uint32_t> counts;
  };
  void flush_chunk();
  static std::string connection_record(const Conn& c);
  static FieldMap file_header_fields(uint64_t index_pos, uint32_t conns, uint32_t chunks);
  void write_file_header(uint64_t index_pos);

  std::string path_, tmp_path_;
  Compression compression_;
  std::size_t threshold_;
  std::ofstream out_;
  uint64_t pos_ = 0;
  bool closed_ = false;
  std::vector<Conn> conns_;
  std::string chunk_;  ///< uncompressed payload being built
  std::map<uint32_t, std::vector<std::pair<RosTime, uint32_t>>> chunk_index_;
  RosTime chunk_start_, chunk_end_;
  bool chunk_has_messages_ = false;
  std::vector<ChunkMeta> chunk_infos_;
};

}  // namespace lvo::rosbag
