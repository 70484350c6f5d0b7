find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per component; CTest sees every test case.
function(hopnav_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hopnav_eval hopnav_telemetry hopnav_cli GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(node)
add_subdirectory(interop)
add_subdirectory(web)
if(HOPNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
