// libFuzzer target: arbitrary bytes as a classic pcap. Reads every UDP datagram (link layers,
// IPv4, fragment reassembly). Anything but lvo::InputError escaping, a crash or a leak is a bug.
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "lvo/errors.hpp"
#include "lvo/ouster/pcap_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/lvo_pcap_fuzz_" + std::to_string(::getpid()) + ".pcap";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    lvo::ouster::PcapFile pcap(path);
    for (int n = 0; n < 1000000; ++n)
      if (!pcap.next_udp()) break;
  } catch (const lvo::InputError&) {
  }
  return 0;
}
