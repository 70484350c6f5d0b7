# A second DDS vendor on the same wire: Cyclone DDS, its idlc on the same IDL
# files as fastddsgen, in a peer program that the node tests drive.
enable_language(C)  # idlc generates C
find_package(CycloneDDS REQUIRED)
file(GLOB_RECURSE HOPNAV_INTEROP_IDL CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET hopnav_cyclone_types
  FILES ${HOPNAV_INTEROP_IDL}
  INCLUDES ${PROJECT_SOURCE_DIR}/idl
  BASE_DIR ${PROJECT_SOURCE_DIR}/idl
  DEFAULT_EXTENSIBILITY final
  NO_TYPE_INFO)

add_executable(hopnav-cyclone-peer cyclone_peer.cpp)
target_link_libraries(hopnav-cyclone-peer PRIVATE hopnav_cyclone_types CycloneDDS::ddsc hopnav_sim hopnav_cli)
target_include_directories(hopnav-cyclone-peer PRIVATE ${PROJECT_SOURCE_DIR}/node)
target_compile_options(hopnav-cyclone-peer PRIVATE -Wno-missing-field-initializers)
