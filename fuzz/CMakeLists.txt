# libFuzzer targets for the bag and pcap parsers (ctest label "fuzz", each run for a bounded time).
# They need clang's -fsanitize=fuzzer: built with the project compiler when it is clang, else with
# a clang++ found on the PATH (compiling the parser sources directly, so they are instrumented).
# Run one longer by hand: build/fuzz/bag_fuzzer -max_total_time=600 build/fuzz/bag_corpus
set(LVO_FUZZ_TIME_S 20 CACHE STRING "seconds each fuzz test runs under ctest")
set(LVO_FUZZ_FLAGS -std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined)
set(LVO_FUZZ_SRC ${PROJECT_SOURCE_DIR}/framework/src)
set(LVO_FUZZ_BAG_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bag_fuzzer.cpp ${LVO_FUZZ_SRC}/rosbag/bag_reader.cpp
    ${LVO_FUZZ_SRC}/rosbag/bag_record.cpp ${LVO_FUZZ_SRC}/rosbag/chunk_codec.cpp ${LVO_FUZZ_SRC}/rosbag/ros_messages.cpp)
set(LVO_FUZZ_PCAP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/pcap_fuzzer.cpp ${LVO_FUZZ_SRC}/ouster/pcap_file.cpp
    ${LVO_FUZZ_SRC}/ouster/ip_reassembler.cpp)

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(LVO_FUZZ_CLANG ${CMAKE_CXX_COMPILER})
else()
  find_program(LVO_FUZZ_CLANG NAMES clang++ clang++-16 clang++-15 clang++-14)
endif()
if(NOT LVO_FUZZ_CLANG)
  message(STATUS "fuzz: no clang++ found; libFuzzer targets not built")
  return()
endif()
# Probe once that this clang links libFuzzer (Debian: libclang-rt-<N>-dev).
set(probe ${CMAKE_CURRENT_BINARY_DIR}/probe.cpp)
file(WRITE ${probe} "#include <cstdint>\n#include <cstddef>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
execute_process(COMMAND ${LVO_FUZZ_CLANG} -fsanitize=fuzzer ${probe} -o ${CMAKE_CURRENT_BINARY_DIR}/probe
                RESULT_VARIABLE probe_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT probe_rc EQUAL 0)
  message(STATUS "fuzz: ${LVO_FUZZ_CLANG} cannot link -fsanitize=fuzzer; libFuzzer targets not built")
  return()
endif()
message(STATUS "fuzz: libFuzzer targets built with ${LVO_FUZZ_CLANG}")

get_target_property(spdlog_defs spdlog::spdlog INTERFACE_COMPILE_DEFINITIONS)
set(spdlog_flags "")
foreach(d ${spdlog_defs})
  list(APPEND spdlog_flags -D${d})
endforeach()
find_library(LVO_FUZZ_SPDLOG NAMES spdlog)
find_library(LVO_FUZZ_FMT NAMES fmt)

function(lvo_fuzzer name sources libs)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_custom_command(OUTPUT ${out}
    COMMAND ${LVO_FUZZ_CLANG} ${LVO_FUZZ_FLAGS} ${spdlog_flags} -I${PROJECT_SOURCE_DIR}/framework/include ${sources} ${libs} -o ${out}
    DEPENDS ${sources} COMMENT "libFuzzer target ${name}" VERBATIM)
  add_custom_target(${name} ALL DEPENDS ${out})
  # Seed corpus: the real sample files when the data folder is there (copied, never committed).
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(MAKE_DIRECTORY ${corpus})
  add_test(NAME fuzz.${name} COMMAND ${out} -max_total_time=${LVO_FUZZ_TIME_S} -rss_limit_mb=2048 -timeout=10 ${corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

lvo_fuzzer(bag_fuzzer "${LVO_FUZZ_BAG_SOURCES}" "${LVO_FUZZ_SPDLOG};${LVO_FUZZ_FMT};${LVO_LZ4_LIBRARY};${LVO_BZ2_LIBRARY}")
lvo_fuzzer(pcap_fuzzer "${LVO_FUZZ_PCAP_SOURCES}" "${LVO_FUZZ_SPDLOG};${LVO_FUZZ_FMT}")

set(data $ENV{LVO_DATA_DIR})
if(NOT data)
  set(data ${PROJECT_SOURCE_DIR}/../shared/data)
endif()
if(EXISTS ${data}/ouster-sdk/bags/512x10_raw.bag)
  file(COPY ${data}/ouster-sdk/bags/512x10_raw.bag DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/bag_fuzzer_corpus)
  file(COPY ${data}/ouster-sdk/pcaps/OS-0-32-U1_v2.2.0_1024x10-single-packet.pcap DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/pcap_fuzzer_corpus)
endif()
