# Google Benchmark programs (not registered with ctest). Run: build/tests/bench/bench_core
find_package(benchmark REQUIRED)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE phigamma::core benchmark::benchmark)
target_include_directories(bench_core PRIVATE ${PHIGAMMA_TESTS_DIR})

# Issue 3, item 5 (informative): <G> at P = 1e-7 against N, with the fitted exponent. Slow.
add_executable(bench_g_scaling g_scaling.cpp)
target_link_libraries(bench_g_scaling PRIVATE phigamma::core)
target_include_directories(bench_g_scaling PRIVATE ${PHIGAMMA_TESTS_DIR})

# Issue 4, acceptance 7 (informative): continuation steps/s and cost per event for N = 6, 16, 64, and
# the exact engine against the paper-style stepper along the same N = 6 paths.
add_executable(bench_continuation bench_continuation.cpp)
target_link_libraries(bench_continuation PRIVATE phigamma::core)

# Issue 5, acceptance 4 (informative): the default N = 6 map on one core and its ratio to the
# brute-force mode on the same grid. Run from the source tree: build/tests/bench/bench_map.
add_executable(bench_map bench_map.cpp)
target_link_libraries(bench_map PRIVATE phigamma::core phigamma::io)

# Issue 6, acceptance 4 (informative): seeds per hour of `phigamma ensemble`, and the speed-up from
# 1 to 2 threads and 1 to 2 MPI ranks. Usage: build/tests/bench/bench_ensemble 64 1.5 8
find_program(PHIGAMMA_MPIRUN NAMES mpirun mpiexec)
add_executable(bench_ensemble bench_ensemble.cpp)
target_compile_definitions(bench_ensemble PRIVATE PHIGAMMA_BIN="$<TARGET_FILE:phigamma>"
                                                  PHIGAMMA_MPIRUN="${PHIGAMMA_MPIRUN}")
add_dependencies(bench_ensemble phigamma)

# Issue 6, large N (informative): dense against sparse linear algebra per continuation operation
# for N = 64 ... 512, and a short sparse pressure path. Usage: build/tests/bench/bench_sparse 1 1e-4
add_executable(bench_sparse bench_sparse.cpp)
target_link_libraries(bench_sparse PRIVATE phigamma::core)
