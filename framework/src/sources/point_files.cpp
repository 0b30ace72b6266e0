#include "lvo/sources/point_files.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "lvo/errors.hpp"

namespace lvo::sources {

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One scalar column of a binary/ascii table: byte offset in a record, type char and size.
struct Column {
  std::string name;
  std::size_t offset = 0;
  char type = 'F';  ///< F float, I signed, U unsigned
  std::size_t size = 4;
};

double read_binary(const char* p, const Column& c) {
  uint8_t b[8] = {};
  std::memcpy(b, p + c.offset, c.size);
  auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  };
  if (c.type == 'F') return c.size == 8 ? as(double{}) : as(float{});
  if (c.type == 'I') return c.size == 1 ? as(int8_t{}) : c.size == 2 ? as(int16_t{}) : c.size == 4 ? as(int32_t{}) : as(int64_t{});
  return c.size == 1 ? as(uint8_t{}) : c.size == 2 ? as(uint16_t{}) : c.size == 4 ? as(uint32_t{}) : as(uint64_t{});
}

/// Fills a PointSet from a table with named columns, by the Ouster / PCL names.
class TableFiller {
 public:
  TableFiller(const std::vector<Column>& cols, const std::string& path, std::size_t n, PointSet& out) : out_(out) {
    auto idx = [&](std::initializer_list<const char*> names) -> int {
      for (const char* name : names)
        for (std::size_t i = 0; i < cols.size(); ++i)
          if (cols[i].name == name) return static_cast<int>(i);
      return -1;
    };
    x_ = idx({"x"}), y_ = idx({"y"}), z_ = idx({"z"});
    if (x_ < 0 || y_ < 0 || z_ < 0) throw InputError(path + ": no x, y, z fields");
    sig_ = idx({"intensity", "signal"}), refl_ = idx({"reflectivity", "reflectance"}),
    nir_ = idx({"ambient", "near_ir", "noise"}), ring_ = idx({"ring"});
    out.xyz.reserve(3 * n);
  }
  template <typename Get>
  void add(Get get) {
    out_.xyz.push_back(static_cast<float>(get(x_)));
    out_.xyz.push_back(static_cast<float>(get(y_)));
    out_.xyz.push_back(static_cast<float>(get(z_)));
    if (sig_ >= 0) out_.signal.push_back(static_cast<float>(get(sig_)));
    if (refl_ >= 0) out_.reflectivity.push_back(static_cast<float>(get(refl_)));
    if (nir_ >= 0) out_.near_ir.push_back(static_cast<float>(get(nir_)));
    if (ring_ >= 0) out_.ring.push_back(static_cast<int>(get(ring_)));
  }

 private:
  PointSet& out_;
  int x_ = -1, y_ = -1, z_ = -1, sig_ = -1, refl_ = -1, nir_ = -1, ring_ = -1;
};

void read_table(const std::string& path, const std::string& bytes, std::size_t data_start, bool binary,
                const std::vector<Column>& cols, std::size_t record_bytes, std::size_t n, PointSet& out) {
  if (binary) {
    const std::size_t have = bytes.size() - data_start;
    if (record_bytes == 0 || n > have / record_bytes)
      throw InputError(path + ": byte " + std::to_string(data_start) + ": header announces " + std::to_string(n) +
                       " points of " + std::to_string(record_bytes) + " bytes, only " + std::to_string(have) + " bytes follow");
    TableFiller fill(cols, path, n, out);
    for (std::size_t i = 0; i < n; ++i) {
      const char* rec = bytes.data() + data_start + i * record_bytes;
      fill.add([&](int c) { return read_binary(rec, cols[static_cast<std::size_t>(c)]); });
    }
    return;
  }
  std::istringstream in(bytes.substr(data_start));
  TableFiller fill(cols, path, std::min<std::size_t>(n, bytes.size() / 2), out);
  std::vector<double> row(cols.size());
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& v : row)
      if (!(in >> v)) throw InputError(path + ": ascii point " + std::to_string(i) + " of " + std::to_string(n) + " is missing or not a number");
    fill.add([&](int c) { return row[static_cast<std::size_t>(c)]; });
  }
}

}  // namespace

PointSet read_kitti_bin(const std::string& path) {
  const std::string bytes = read_all(path);
  if (bytes.size() % 16 != 0)
    throw InputError(path + ": " + std::to_string(bytes.size()) + " bytes is not a multiple of 16 (KITTI velodyne scans are float32 x, y, z, reflectance)");
  PointSet s;
  const std::size_t n = bytes.size() / 16;
  s.xyz.resize(3 * n);
  s.reflectivity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float p[4];
    std::memcpy(p, bytes.data() + 16 * i, 16);
    s.xyz[3 * i] = p[0], s.xyz[3 * i + 1] = p[1], s.xyz[3 * i + 2] = p[2];
    s.reflectivity[i] = p[3] * 255.0f;  // KITTI reflectance is 0..1; Ouster reflectivity is 0..255
  }
  return s;
}

PointSet read_pcd(const std::string& path) {
  const std::string bytes = read_all(path);
  std::map<std::string, std::vector<std::string>> h;
  std::size_t pos = 0;
  std::string data_kind;
  while (pos < bytes.size()) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) throw InputError(path + ": PCD header has no DATA line");
    std::istringstream line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    if (!(line >> key) || key[0] == '#') continue;
    std::vector<std::string> vals;
    for (std::string v; line >> v;) vals.push_back(v);
    if (key == "DATA") {
      data_kind = vals.empty() ? "" : vals[0];
      break;
    }
    h[key] = vals;
  }
  if (data_kind != "ascii" && data_kind != "binary")
    throw InputError(path + ": PCD DATA '" + data_kind + "' is not supported (expected ascii or binary; re-save binary_compressed files uncompressed)");
  const auto& names = h["FIELDS"];
  const auto& sizes = h["SIZE"];
  const auto& types = h["TYPE"];
  auto counts = h["COUNT"];
  if (names.empty() || sizes.size() != names.size() || types.size() != names.size())
    throw InputError(path + ": PCD header needs FIELDS, SIZE and TYPE with one entry per field");
  if (counts.empty()) counts.assign(names.size(), "1");
  std::vector<Column> cols;
  std::size_t offset = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::size_t size = std::stoul(sizes[i]);
    const std::size_t count = i < counts.size() ? std::stoul(counts[i]) : 1;
    const char t = types[i].empty() ? '?' : types[i][0];
    if ((size != 1 && size != 2 && size != 4 && size != 8) || (t != 'F' && t != 'I' && t != 'U') || count == 0 || count > 4096)
      throw InputError(path + ": PCD field '" + names[i] + "' has an unsupported SIZE/TYPE/COUNT");
    // Multi-element fields (e.g. PCL padding "_") keep only their first element.
    for (std::size_t k = 0; k < count; ++k) cols.push_back({k == 0 ? names[i] : names[i] + "_" + std::to_string(k), offset + k * size, t, size});
    offset += size * count;
  }
  std::size_t n = 0;
  if (h.count("POINTS") && !h["POINTS"].empty()) n = std::stoull(h["POINTS"][0]);
  else if (h.count("WIDTH") && h.count("HEIGHT")) n = std::stoull(h["WIDTH"][0]) * std::stoull(h["HEIGHT"][0]);
  PointSet s;
  read_table(path, bytes, pos, data_kind == "binary", cols, offset, n, s);
  return s;
}

PointSet read_ply(const std::string& path) {
  const std::string bytes = read_all(path);
  if (bytes.rfind("ply", 0) != 0) throw InputError(path + ": byte 0: not a PLY file (expected 'ply')");
  std::size_t pos = 0;
  std::string format;
  std::size_t n = 0;
  bool in_vertex = false, vertex_seen = false;
  std::vector<Column> cols;
  std::size_t offset = 0;
  const std::map<std::string, std::pair<char, std::size_t>> types = {
      {"char", {'I', 1}},  {"int8", {'I', 1}},    {"uchar", {'U', 1}},  {"uint8", {'U', 1}},   {"short", {'I', 2}},
      {"int16", {'I', 2}}, {"ushort", {'U', 2}},  {"uint16", {'U', 2}}, {"int", {'I', 4}},     {"int32", {'I', 4}},
      {"uint", {'U', 4}},  {"uint32", {'U', 4}},  {"float", {'F', 4}},  {"float32", {'F', 4}}, {"double", {'F', 8}},
      {"float64", {'F', 8}}};
  while (true) {
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) throw InputError(path + ": PLY header has no end_header line");
    std::istringstream line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    std::string key;
    line >> key;
    if (key == "end_header") break;
    if (key == "format") line >> format;
    if (key == "element") {
      std::string name;
      line >> name >> n;
      if (vertex_seen && in_vertex) in_vertex = false;
      if (name == "vertex") {
        if (vertex_seen) throw InputError(path + ": PLY has two vertex elements");
        in_vertex = vertex_seen = true;
      } else if (!vertex_seen) {
        throw InputError(path + ": PLY element '" + name + "' precedes 'vertex' (only vertex-first files are supported)");
      }
    }
    if (key == "property" && in_vertex) {
      std::string type, name;
      line >> type >> name;
      const auto t = types.find(type);
      if (t == types.end()) throw InputError(path + ": PLY vertex property '" + name + "' has unsupported type '" + type + "'");
      cols.push_back({name, offset, t->second.first, t->second.second});
      offset += t->second.second;
    }
  }
  if (!vertex_seen) throw InputError(path + ": PLY has no vertex element");
  if (format != "ascii" && format != "binary_little_endian")
    throw InputError(path + ": PLY format '" + format + "' is not supported (expected ascii or binary_little_endian)");
  PointSet s;
  read_table(path, bytes, pos, format != "ascii", cols, offset, n, s);
  return s;
}

}  // namespace lvo::sources
