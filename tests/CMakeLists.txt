add_subdirectory(unit)
if(HOPNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
