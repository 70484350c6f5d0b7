# Tests across processes: the node, replay and a subscriber over DDS.
function(hopnav_node_test name)
  hopnav_unit_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE hopnav_node)
  target_compile_definitions(${name} PRIVATE HOPNAV_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(${name} hopnav-node hopnav-replay hopnav-echo)
endfunction()

hopnav_node_test(test_node_replay test_node_replay.cpp)
hopnav_node_test(test_node_bad_input test_node_bad_input.cpp)
hopnav_node_test(test_node_fleet test_node_fleet.cpp)
hopnav_node_test(test_node_large_images test_node_large_images.cpp)
hopnav_node_test(test_node_cyclone test_node_cyclone.cpp)
add_dependencies(test_node_cyclone hopnav-cyclone-peer)
