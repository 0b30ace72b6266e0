#include "lvo/scan_source.hpp"

#include <filesystem>
#include <fstream>
#include <memory>

#include "lvo/errors.hpp"
#include "lvo/ouster/metadata_json.hpp"
#include "lvo/ouster/pcap_file.hpp"
#include "lvo/ouster/pcap_scan_source.hpp"

namespace lvo {

namespace fs = std::filesystem;

std::string default_metadata_path(const std::string& input_path) {
  return fs::path(input_path).replace_extension(".json").string();
}

std::string supported_input_formats() {
  return "pcap (classic libpcap capture of Ouster lidar UDP packets, with its metadata JSON)";
}

std::unique_ptr<ScanSource> open_scan_source(const std::string& input_path, const SourceOptions& options) {
  std::error_code ec;
  if (!fs::exists(input_path, ec)) throw InputError(input_path + ": no such file; expected a recording (" + supported_input_formats() + ")");
  if (fs::is_directory(input_path, ec))
    throw InputError(input_path + ": is a directory; expected a recording file (" + supported_input_formats() + ")");
  std::ifstream in(input_path, std::ios::binary);
  if (!in) throw InputError(input_path + ": cannot open file for reading");
  uint8_t magic[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(magic), sizeof magic);
  const auto got = static_cast<std::size_t>(in.gcount());

  switch (ouster::detect_capture_magic(magic, got)) {
    case ouster::CaptureMagic::Pcap: {
      const bool explicit_meta = !options.metadata_path.empty();
      const std::string meta = explicit_meta ? options.metadata_path : default_metadata_path(input_path);
      if (!fs::exists(meta, ec))
        throw InputError(input_path + ": metadata JSON not found: tried " + meta +
                         (explicit_meta ? std::string(" (given with -m)")
                                        : std::string(" (same name as the pcap); name it with -m/--meta <file.json>")));
      auto sensor = std::make_shared<const SensorInfo>(ouster::parse_metadata_file(meta));
      return std::make_unique<ouster::PcapScanSource>(input_path, std::move(sensor), options);
    }
    case ouster::CaptureMagic::PcapNg:
      throw InputError(input_path + ": is a pcapng capture; convert it to classic pcap "
                                    "('editcap -F pcap in.pcapng out.pcap'). Supported: " + supported_input_formats());
    case ouster::CaptureMagic::Unknown:
      break;
  }
  throw InputError(input_path + ": unknown input format" + (got < 4 ? std::string(" (file shorter than 4 bytes)") : std::string()) +
                   "; supported: " + supported_input_formats());
}

}  // namespace lvo
