# libFuzzer targets (the `fuzz` preset: clang, address and undefined-behaviour sanitizers):
# the replay log reader, the world-file loader and the map_server PGM/YAML reader. Seed
# corpora are in fuzz/corpus/<target>/; docs/replay.md gives the runs and what they found.
foreach(target log_reader world_file map_server)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The log reader's target takes the two host/replay files it exercises (commands, options)
# without the rest of the host (storage, SQLite).
target_sources(fuzz_log_reader PRIVATE ${PROJECT_SOURCE_DIR}/host/replay/command_codec.cpp
                                       ${PROJECT_SOURCE_DIR}/host/replay/option_table.cpp)
magellan_include_view(fuzz_log_reader fuzz host/replay)
target_link_libraries(fuzz_log_reader PRIVATE magellan_replay magellan_controller)
target_link_libraries(fuzz_world_file PRIVATE magellan_sim)
target_link_libraries(fuzz_map_server PRIVATE magellan_hal_io)
