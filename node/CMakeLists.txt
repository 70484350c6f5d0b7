# The DDS adapter around the pure library in src/: ROS 2 message types,
# conversions, the node, and the replay/echo tools.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library with no CMake package; its
# compile definitions (OpenSSL/zlib/brotli) must match how it was built.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
include(msgs.cmake)

# The OpenAPI document of the HTTP API, compiled in from docs/ (one source).
set(HOPNAV_OPENAPI_SOURCE ${PROJECT_SOURCE_DIR}/docs/openapi.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HOPNAV_OPENAPI_SOURCE})
file(READ ${HOPNAV_OPENAPI_SOURCE} OPENAPI_JSON)
configure_file(http/openapi_json.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/openapi_json.cpp @ONLY)

add_library(hopnav_node STATIC
  dds/dds_participant.cpp
  dds/dds_security.cpp
  dds/qos.cpp
  messages/input_messages.cpp
  messages/output_messages.cpp
  messages/px4_messages.cpp
  autopilot/px4_options.cpp
  autopilot/px4_link.cpp
  node_config.cpp
  config_reference.cpp
  navigation_node.cpp
  http/http_options.cpp
  http/access.cpp
  http/api_documents.cpp
  http/status_server.cpp
  http/api_routes.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/openapi_json.cpp
)
target_include_directories(hopnav_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hopnav_node PUBLIC hopnav_core hopnav_maps hopnav_telemetry hopnav_msgs PkgConfig::HTTPLIB)

# What the tools beside the node add: datasets as the messages a vehicle publishes.
add_library(hopnav_node_tools STATIC messages/dataset_messages.cpp)
target_link_libraries(hopnav_node_tools PUBLIC hopnav_node hopnav_sim)
target_compile_definitions(hopnav_node PUBLIC HOPNAV_VERSION="${PROJECT_VERSION}")

hopnav_program(hopnav-node apps/hopnav_node.cpp hopnav_node)
hopnav_program(hopnav-replay apps/hopnav_replay.cpp hopnav_node_tools)
hopnav_program(hopnav-echo apps/hopnav_echo.cpp hopnav_node_tools)
hopnav_program(hopnav-config apps/hopnav_config.cpp hopnav_node)
