# Tests on the real imagery of ../shared/data; each skips when it is absent.
hopnav_test(test_shared_maps integration test_shared_maps.cpp)
target_link_libraries(test_shared_maps PRIVATE GDAL::GDAL)
hopnav_test(test_shared_registration integration test_shared_registration.cpp)
hopnav_test(test_shared_scenarios integration test_shared_scenarios.cpp)
hopnav_test(test_shared_caliterra integration test_shared_caliterra.cpp)
hopnav_test(test_shared_map_formats integration test_shared_map_formats.cpp)
