# Tests of src/io.
# Suite names start with "io_" so that `ctest -R io` includes these tests and `-R ^io_` selects
# exactly them (ctest matches the discovered GoogleTest names, not the target names).
phigamma_test(test_io_atomic_file test_atomic_file.cpp)
phigamma_test(test_io_h5_util test_h5_util.cpp)
phigamma_test(test_io_provenance test_provenance.cpp)
phigamma_test(test_io_packing_io test_packing_io.cpp)
phigamma_test(test_io_family_io test_family_io.cpp)
phigamma_test(test_io_map_io test_map_io.cpp)
foreach(t test_io_atomic_file test_io_h5_util test_io_provenance test_io_packing_io test_io_family_io
          test_io_map_io)
  target_link_libraries(${t} PRIVATE phigamma::io)
  target_compile_options(${t} PRIVATE -Wall -Wextra)
endforeach()
