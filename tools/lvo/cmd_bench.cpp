// `lvo bench`: per-stage speed of a pipeline on an input (issue 7). The figures come from the
// runner's per-scan timing (diagnostics.csv columns) through lvo::bench::run_bench.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "args.hpp"
#include "commands.hpp"
#include "lvo/bench/bench.hpp"
#include "lvo/errors.hpp"
#include "lvo/graph/pipeline_config.hpp"

namespace lvo::cli {

namespace {
const std::vector<OptionSpec>& bench_options() {
  static const std::vector<OptionSpec> specs = {
      {"config", 'c', true, "pipeline YAML (e.g. configs/orb_intensity.yaml)", "FILE"},
      {"input", 'i', true, "recording: Ouster pcap", "PATH"},
      {"meta", 'm', true, "metadata JSON (default: <input stem>.json next to the input)", "JSON"},
      {"output", 'o', true, "also write the results as JSON to this file", "JSON"},
      {"repeat", 0, true, "passes over the input, pipeline reset between passes (default 1)", "N"},
      {"threads", 0, true, "1 (default) or 2: decode, projection and detection (frontend prepare) of scan k+1 overlap the rest of scan k, and OpenCV's pool has 2 threads", "T"},
      {"max-scans", 0, true, "use at most N scans of the input per pass (default: all)", "N"},
      {"stream", 0, false, "decode from the input in every pass like `lvo run` (default: scans preloaded)", ""},
      {"synthetic-yaw", 0, true, "single-scan input: make a sequence rotating it K columns per scan", "K"},
      {"synthetic-scans", 0, true, "length of that sequence (default 50)", "N"},
      {"gt", 0, true, "reference poses (KITTI, one per scan, e.g. lvo sim's gt.kitti): report step errors", "KITTI"},
      {"max-missing-columns", 0, true, "drop frames missing more than this fraction of columns (default 0.1)", "F"},
      {"help", 'h', false, "this help", ""},
  };
  return specs;
}
}  // namespace

int cmd_bench(const std::vector<std::string>& argv) {
  const Args args(argv, bench_options());
  if (args.has("help")) {
    std::printf("usage: lvo bench -c CONFIG -i INPUT [--repeat N] [--threads T] [-o bench.json]\n\n"
                "Runs the pipeline on the input and prints per-stage median / p95 / mean ms per scan (decode,\n"
                "project, detect, match, lift, reject, solve, total), scans/s, CPU time and peak RSS. OpenCV's\n"
                "thread pool is set to --threads (cv::setNumThreads), so --threads 1 is one core. The log line\n"
                "'CPU ms per scan' splits the work into the two pipelined stages and bounds the 2-thread speedup.\n\n%s",
                format_options(bench_options()).c_str());
    return 0;
  }
  if (!args.positionals().empty()) throw UsageError{"unexpected argument '" + args.positionals().front() + "'"};
  bench::BenchOptions o;
  const std::string config_path = args.require("config");
  o.input_path = args.require("input");
  o.source.metadata_path = args.get("meta").value_or("");
  o.source.max_missing_column_fraction = args.get_double("max-missing-columns", 0.1);
  o.repeat = static_cast<int>(args.get_int("repeat", 1));
  o.threads = static_cast<int>(args.get_int("threads", 1));
  o.max_scans = static_cast<uint64_t>(std::max(0LL, args.get_int("max-scans", 0)));
  o.stream = args.has("stream");
  o.synthetic_yaw_px = static_cast<int>(args.get_int("synthetic-yaw", 0));
  o.synthetic_scans = static_cast<int>(args.get_int("synthetic-scans", 50));
  o.gt_kitti_path = args.get("gt").value_or("");
  if (o.repeat < 1) throw UsageError{"--repeat must be >= 1"};
  if (o.threads != 1 && o.threads != 2) throw UsageError{"--threads must be 1 or 2"};
  if (o.synthetic_scans < 2) throw UsageError{"--synthetic-scans must be >= 2"};

  host::PluginRegistry registry;
  const PipelineConfig config = load_pipeline_config(config_path, registry);
  const bench::BenchResult r = bench::run_bench(config, o);
  std::printf("%s", bench::bench_text(r).c_str());
  if (const auto out = args.get("output")) {
    const std::string tmp = *out + ".tmp";
    {
      std::ofstream f(tmp);
      if (!f) throw InputError(*out + ": cannot write");
      f << bench::bench_json(r);
    }
    std::filesystem::rename(tmp, *out);
  }
  return 0;
}

}  // namespace lvo::cli

LVO_REGISTER_COMMAND("bench", lvo::cli::cmd_bench, "time a pipeline per stage on an input: ms per scan, scans/s, RSS");
