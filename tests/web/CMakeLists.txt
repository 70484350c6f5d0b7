# The dashboard: its pure JavaScript modules under Node's test runner, and
# the whole page in headless Chromium against a running node.
find_program(HOPNAV_NODEJS_EXECUTABLE NAMES node nodejs)
if(NOT HOPNAV_NODEJS_EXECUTABLE)
  message(WARNING "Node.js not found: the dashboard tests will fail (scripts/setup.sh installs it)")
  set(HOPNAV_NODEJS_EXECUTABLE "")
endif()

add_test(NAME WebModules.GeometryTrackAndFormatting
         COMMAND ${HOPNAV_NODEJS_EXECUTABLE} --test ${PROJECT_SOURCE_DIR}/web/tests/unit/)
set_tests_properties(WebModules.GeometryTrackAndFormatting PROPERTIES LABELS unit)

hopnav_test(test_dashboard_browser browser REALTIME test_dashboard_browser.cpp)
target_link_libraries(test_dashboard_browser PRIVATE hopnav_node_tools)
target_include_directories(test_dashboard_browser PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(test_dashboard_browser PRIVATE
  HOPNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HOPNAV_NODEJS="${HOPNAV_NODEJS_EXECUTABLE}"
  HOPNAV_ARTIFACT_DIR="${CMAKE_BINARY_DIR}/test-artifacts")
add_dependencies(test_dashboard_browser hopnav-node hopnav-replay)
