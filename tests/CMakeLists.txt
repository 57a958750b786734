# GoogleTest suite, mirroring src/. Slow large-N checks carry the label "slow".
include(GoogleTest)
set(PHIGAMMA_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(phigamma_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE phigamma::core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PHIGAMMA_TESTS_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

phigamma_test(test_model_energy model/test_energy.cpp)
phigamma_test(test_model_stress model/test_stress.cpp)
phigamma_test(test_model_affine model/test_affine.cpp)
phigamma_test(test_model_terms model/test_terms.cpp)
phigamma_test(test_model_contact_network model/test_contact_network.cpp)

add_subdirectory(geometry)
add_subdirectory(io)

# Expensive ensembles and large-N cases: run with `ctest -L slow`, excluded by `ctest -LE slow`.
function(phigamma_slow_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE phigamma::core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PHIGAMMA_TESTS_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 3600)
endfunction()

phigamma_test(test_model_love_balance model/test_love_balance.cpp)
phigamma_test(test_model_neighbour_list model/test_neighbour_list.cpp)

add_subdirectory(minimize)
add_subdirectory(protocols)
add_subdirectory(mechanics)
add_subdirectory(continuation)
add_subdirectory(maps)
add_subdirectory(analysis)
add_subdirectory(ensemble)
add_subdirectory(apps)
if(PHIGAMMA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Figure script apps/plot_map.py on synthetic maps. It needs the Debian python3 with h5py and
# matplotlib (not a pyenv python3), hence the fixed search path; exit 77 = module missing = skip.
find_program(PHIGAMMA_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PHIGAMMA_SYSTEM_PYTHON)
  add_test(NAME figures.plot_map
           COMMAND ${PHIGAMMA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/figures/test_plot_map.py
                   ${PROJECT_SOURCE_DIR}/apps/plot_map.py)
  set_tests_properties(figures.plot_map PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS figures)
else()
  message(STATUS "figures.plot_map: no /usr/bin/python3, test not registered")
endif()
