# GoogleTest suite, mirroring src/. Slow large-N checks carry the label "slow".
include(GoogleTest)
function(phigamma_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE phigamma::core GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

phigamma_test(test_model_energy model/test_energy.cpp)
phigamma_test(test_model_stress model/test_stress.cpp)
phigamma_test(test_model_affine model/test_affine.cpp)
