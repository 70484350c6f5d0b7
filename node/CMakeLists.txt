# The DDS adapter around the pure library in src/: ROS 2 message types,
# conversions, the node, and the replay/echo tools.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library with no CMake package; its
# compile definitions (OpenSSL/zlib/brotli) must match how it was built.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
include(msgs.cmake)

add_library(hopnav_node STATIC
  dds/dds_participant.cpp
  dds/dds_security.cpp
  dds/qos.cpp
  messages/input_messages.cpp
  messages/output_messages.cpp
  messages/dataset_messages.cpp
  node_config.cpp
  navigation_node.cpp
  http/http_options.cpp
  http/access.cpp
  http/api_documents.cpp
  http/status_server.cpp
)
target_include_directories(hopnav_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopnav_node PUBLIC hopnav_core hopnav_msgs PkgConfig::HTTPLIB)
target_compile_definitions(hopnav_node PUBLIC HOPNAV_VERSION="${PROJECT_VERSION}")

add_executable(hopnav-node apps/hopnav_node.cpp ${PROJECT_SOURCE_DIR}/src/apps/cli_args.cpp)
target_link_libraries(hopnav-node PRIVATE hopnav_node)
add_executable(hopnav-replay apps/hopnav_replay.cpp ${PROJECT_SOURCE_DIR}/src/apps/cli_args.cpp)
target_link_libraries(hopnav-replay PRIVATE hopnav_node)
add_executable(hopnav-echo apps/hopnav_echo.cpp ${PROJECT_SOURCE_DIR}/src/apps/cli_args.cpp)
target_link_libraries(hopnav-echo PRIVATE hopnav_node)
