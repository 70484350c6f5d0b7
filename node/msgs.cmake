# ROS 2 message types from idl/, generated at build time by fastddsgen with
# ROS 2 type names (pkg::msg::dds_::Type_). One fastddsgen run per package;
# it also writes copies of the included packages' types next to the package's
# own, which are ignored: each type is compiled once, from its own package.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(HOPNAV_IDL_DIR ${PROJECT_SOURCE_DIR}/idl)
set(HOPNAV_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
file(GLOB_RECURSE HOPNAV_ALL_IDL CONFIGURE_DEPENDS ${HOPNAV_IDL_DIR}/*.idl)

# One fastddsgen at a time: it preprocesses each IDL file into
# /tmp/<file name>.cc, so two runs at once on files of the same name
# (px4_msgs' and px4_msgs_1_15's VehicleGlobalPosition.idl) read each other's
# and one wrote no PubSubTypes (a clean two-core build). Two builds of the
# same IDL in different folders at the same moment can still collide there.
set_property(GLOBAL APPEND PROPERTY JOB_POOLS hopnav_fastddsgen=1)

set(HOPNAV_MSG_SOURCES "")
foreach(package builtin_interfaces std_msgs geometry_msgs sensor_msgs geographic_msgs mavros_msgs hopnav_msgs px4_msgs px4_msgs_1_15)
  file(GLOB package_idl CONFIGURE_DEPENDS ${HOPNAV_IDL_DIR}/${package}/msg/*.idl)
  set(out_dir ${HOPNAV_GENERATED_DIR}/${package}/msg)
  set(outputs "")
  foreach(idl ${package_idl})
    get_filename_component(type ${idl} NAME_WE)
    list(APPEND outputs ${out_dir}/${type}.cxx ${out_dir}/${type}PubSubTypes.cxx
                        ${out_dir}/${type}.h ${out_dir}/${type}PubSubTypes.h)
    list(APPEND HOPNAV_MSG_SOURCES ${out_dir}/${type}.cxx ${out_dir}/${type}PubSubTypes.cxx)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${FASTDDSGEN} -typeros2 -replace -I ${HOPNAV_IDL_DIR} -d ${out_dir} ${package_idl}
    DEPENDS ${HOPNAV_ALL_IDL}
    COMMENT "fastddsgen: ${package}"
    JOB_POOL hopnav_fastddsgen
    VERBATIM)
endforeach()

add_library(hopnav_msgs STATIC ${HOPNAV_MSG_SOURCES})
target_include_directories(hopnav_msgs SYSTEM PUBLIC ${HOPNAV_GENERATED_DIR})
target_link_libraries(hopnav_msgs PUBLIC fastrtps fastcdr)
# Generated code: not ours to lint. Its serialisation is copies and byte
# swaps, so -O1 costs nothing measurable and halves its compile time.
target_compile_options(hopnav_msgs PRIVATE -w)
if(NOT HOPNAV_SANITIZE AND NOT HOPNAV_FUZZ)
  target_compile_options(hopnav_msgs PRIVATE -O1)
endif()
set_target_properties(hopnav_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
