add_executable(hop-bench-accuracy registration_accuracy.cpp ${PROJECT_SOURCE_DIR}/src/apps/cli_args.cpp)
target_link_libraries(hop-bench-accuracy PRIVATE hopnav_core)

find_package(benchmark REQUIRED)
add_executable(hop-bench-core bench_core.cpp bench_tracking.cpp)
target_link_libraries(hop-bench-core PRIVATE hopnav_core benchmark::benchmark)
