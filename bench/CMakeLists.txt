# Google Benchmark micro-benchmarks of the hot kernels (issue 7). Built with the project when
# libbenchmark is found; run with `cmake --build <dir> --target bench` (never by ctest).
# They read the Ouster SDK sample OS-2-128-U1_v2.3.0_1024x10.pcap (one 1024x128 scan with every
# channel) from $LVO_DATA_DIR/ouster-sdk or ../shared/data/ouster-sdk next to the checkout.
add_executable(lvo_microbench
  bench_data.cpp
  ouster_bench.cpp
  image_bench.cpp
  brisk_bench.cpp
  geometry_bench.cpp
  p2plane_bench.cpp)
target_compile_definitions(lvo_microbench PRIVATE LVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lvo_microbench PRIVATE
  lvo_framework lvo_projector_common lvo_frontend_common lvo_geometry_common lvo_p2plane_core
  benchmark::benchmark lvo_warnings)
add_custom_target(bench
  COMMAND lvo_microbench --benchmark_min_time=0.3 --benchmark_counters_tabular=true
  DEPENDS lvo_microbench
  USES_TERMINAL
  COMMENT "Google Benchmark micro-benchmarks (single thread)")
