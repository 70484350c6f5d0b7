find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per component; CTest sees every test case, labelled by its
# suite: unit (repository data only), integration (../shared/data), node (the
# node and its tools as processes over DDS), browser (the dashboard in
# Chromium), fuzz (the fuzz targets on their seed corpora). `ctest -L unit`
# runs the quick ones. REALTIME tests assert on keeping up with a replay in
# real time: they hold the "realtime" resource lock, so no two of them load
# the cores at once.
# ONE_PROCESS suites share one expensive set-up (a flight through a node) in
# SetUpTestSuite: CTest runs each of them as one test, one process; every
# other test case is a CTest test of its own.
function(hopnav_test name label)
  cmake_parse_arguments(TEST "REALTIME" "" "ONE_PROCESS" ${ARGN})
  add_executable(${name} ${TEST_UNPARSED_ARGUMENTS})
  # One source file: a unity build gains nothing, and it makes GCC warn about
  # fixtures in anonymous namespaces (-Wsubobject-linkage: the file is then an
  # included one).
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(${name} PRIVATE hopnav_eval hopnav_telemetry hopnav_cli GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  # Tests that drive processes: their own code does little but its headers
  # (DDS, HTTP) are heavy to compile, so compile time counts more than speed.
  if(NOT HOPNAV_SANITIZE AND label MATCHES "^(node|browser)$")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  set(properties LABELS ${label})
  if(TEST_REALTIME)
    list(APPEND properties RESOURCE_LOCK realtime)
  endif()
  set(filter "")
  foreach(suite ${TEST_ONE_PROCESS})
    add_test(NAME ${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${suite} PROPERTIES ${properties})
    string(APPEND filter ":${suite}.*")
  endforeach()
  if(filter)
    string(SUBSTRING "${filter}" 1 -1 filter)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${filter}" PROPERTIES ${properties})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  endif()
endfunction()

function(hopnav_unit_test name)
  hopnav_test(${name} unit ${ARGN})
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(node)
add_subdirectory(interop)
add_subdirectory(web)
if(HOPNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
