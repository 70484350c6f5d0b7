# libFuzzer targets, one per entry point of outside data. With HOPNAV_FUZZ
# (scripts/fuzz.sh: clang, ASan, UBSan) they are fuzzers; in the normal
# build each is linked with replay_main.cpp and CTest runs it on its seed
# corpus (FuzzCorpus.<target>).
set(HOPNAV_FUZZ_TARGETS fuzz_image_message fuzz_sensor_messages fuzz_config_json fuzz_scenario_json fuzz_dataset
    fuzz_georeference fuzz_http_requests fuzz_flight_log fuzz_map_cache)

foreach(target ${HOPNAV_FUZZ_TARGETS})
  if(HOPNAV_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${target}.cpp replay_main.cpp)
    add_test(NAME FuzzCorpus.${target} COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(FuzzCorpus.${target} PROPERTIES LABELS fuzz)
  endif()
  target_link_libraries(${target} PRIVATE hopnav_node_tools)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# Not a fuzzer: writes the DDS targets' binary seeds (scripts/fuzz.sh --write-seeds).
add_executable(fuzz_write_seeds write_seeds.cpp)
target_link_libraries(fuzz_write_seeds PRIVATE hopnav_node_tools)
