# Tests of the phigamma program itself (the binary, run as a user would).
# ensemble: a serial reference run is a ctest fixture; the threaded, MPI and killed-and-resumed
# runs of the same ensemble are compared with it.
set(ENSEMBLE_DIR ${CMAKE_CURRENT_BINARY_DIR}/ensemble_n16)
add_test(NAME apps.ensemble_serial_reference
         COMMAND sh -c "mkdir -p '${ENSEMBLE_DIR}' && '$<TARGET_FILE:phigamma>' ensemble '${CMAKE_CURRENT_SOURCE_DIR}/ensemble_n16.json' -o '${ENSEMBLE_DIR}/serial.h5' --threads 1 --fresh")
set_tests_properties(apps.ensemble_serial_reference PROPERTIES FIXTURES_SETUP ensemble_reference TIMEOUT 600)

find_program(PHIGAMMA_MPIRUN NAMES mpirun mpiexec)
add_executable(test_apps_ensemble test_ensemble_command.cpp)
target_link_libraries(test_apps_ensemble PRIVATE phigamma::io GTest::gtest_main)
target_include_directories(test_apps_ensemble PRIVATE ${PHIGAMMA_TESTS_DIR})
target_compile_definitions(test_apps_ensemble PRIVATE
  PHIGAMMA_BIN="$<TARGET_FILE:phigamma>"
  ENSEMBLE_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/ensemble_n16.json"
  ENSEMBLE_DIR="${ENSEMBLE_DIR}"
  MPIRUN="${PHIGAMMA_MPIRUN}"
  MPI_BUILT=$<BOOL:${MPI_CXX_FOUND}>)
add_dependencies(test_apps_ensemble phigamma)
gtest_discover_tests(test_apps_ensemble DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED ensemble_reference TIMEOUT 600)

# apps/plot_ensemble.py on the reference ensemble (Debian python3 with h5py and matplotlib).
find_program(PHIGAMMA_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(PHIGAMMA_SYSTEM_PYTHON)
  add_test(NAME figures.plot_ensemble
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_ensemble.sh ${PHIGAMMA_SYSTEM_PYTHON}
                   ${PROJECT_SOURCE_DIR}/apps/plot_ensemble.py ${ENSEMBLE_DIR})
  set_tests_properties(figures.plot_ensemble PROPERTIES FIXTURES_REQUIRED ensemble_reference TIMEOUT 300 LABELS figures)
endif()

# map: killed with SIGKILL after a few columns and resumed, the same file as an uninterrupted run
# (compared by compare_h5.py with the Debian python3 and h5py; skipped without them).
if(PHIGAMMA_SYSTEM_PYTHON)
  add_test(NAME apps.map_resume
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_map_resume.sh $<TARGET_FILE:phigamma> ${PHIGAMMA_SYSTEM_PYTHON}
                   ${CMAKE_CURRENT_SOURCE_DIR}/compare_h5.py ${CMAKE_CURRENT_SOURCE_DIR}/map_small.json
                   ${CMAKE_CURRENT_BINARY_DIR}/map_resume)
  set_tests_properties(apps.map_resume PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
