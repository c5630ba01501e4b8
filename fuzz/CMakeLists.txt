# libFuzzer targets (the `fuzz` preset: clang, address and undefined-behaviour sanitizers):
# the replay log reader, the world-file loader and the map_server PGM/YAML reader. Seed
# corpora are in fuzz/corpus/<target>/; docs/replay.md gives the runs and what they found.
foreach(target log_reader world_file map_server)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
magellan_include_view(fuzz_log_reader fuzz)
target_link_libraries(fuzz_log_reader PRIVATE magellan_host_replay)
target_link_libraries(fuzz_world_file PRIVATE magellan_sim)
target_link_libraries(fuzz_map_server PRIVATE magellan_hal_io)
