# Tests on the real imagery of ../shared/data; each skips when it is absent.
hopnav_unit_test(test_shared_maps test_shared_maps.cpp)
target_link_libraries(test_shared_maps PRIVATE GDAL::GDAL)
hopnav_unit_test(test_shared_registration test_shared_registration.cpp)
hopnav_unit_test(test_shared_scenarios test_shared_scenarios.cpp)
hopnav_unit_test(test_shared_caliterra test_shared_caliterra.cpp)
