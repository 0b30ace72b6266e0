#pragma once
// What the kernel knows about this process and machine, for benchmark reports (Linux /proc).
#include <string>

namespace lvo::bench {

double rss_mb();       ///< VmRSS now
double peak_rss_mb();  ///< VmHWM: the largest RSS so far
double cpu_seconds();  ///< user + system time of the whole process (all threads)
double thread_cpu_seconds();  ///< CPU time of the calling thread (not counting time it waited for a core)
double loadavg_1min();
/// e.g. "AMD EPYC, 2 CPUs, Debian GNU/Linux 12 (bookworm)".
std::string machine_description();

}  // namespace lvo::bench
