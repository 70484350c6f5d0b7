add_executable(hop-bench-accuracy registration_accuracy.cpp)
target_link_libraries(hop-bench-accuracy PRIVATE hopnav_eval hopnav_cli)

add_executable(hop-bench-ceiling bench_ceiling.cpp)
target_link_libraries(hop-bench-ceiling PRIVATE hopnav_eval hopnav_cli)

find_package(benchmark REQUIRED)
add_executable(hop-bench-core bench_core.cpp bench_tracking.cpp bench_flight.cpp bench_large_map.cpp)
target_link_libraries(hop-bench-core PRIVATE hopnav_eval benchmark::benchmark)
target_include_directories(hop-bench-core PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_executable(hopnav-bench-latency bench_node_latency.cpp)
target_link_libraries(hopnav-bench-latency PRIVATE hopnav_node_tools hopnav_cli)
target_include_directories(hopnav-bench-latency PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(hopnav-bench-latency PRIVATE HOPNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(hopnav-bench-latency hopnav-node)

add_executable(hop-bench-scale bench_scale.cpp)
target_link_libraries(hop-bench-scale PRIVATE hopnav_sim hopnav_cli)
