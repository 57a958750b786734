# Tests of src/maps (issue 5).
phigamma_test(test_maps_map test_map.cpp)
