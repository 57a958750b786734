# Tests of src/continuation (issue 4, acceptance 1, 2, 3 and 5). The N = 16 six-seed ensembles, whose
# jump changes take 25-60 s each, are slow-labelled.
phigamma_test(test_continuation_stress_dilatancy test_stress_dilatancy.cpp)
phigamma_slow_test(test_continuation_stress_dilatancy_slow test_stress_dilatancy_slow.cpp)
phigamma_test(test_continuation_engine test_engine.cpp)
phigamma_slow_test(test_continuation_engine_slow test_engine_slow.cpp)
phigamma_test(test_continuation_stepper test_stepper.cpp)
phigamma_test(test_continuation_gauged_solve test_gauged_solve.cpp)
phigamma_test(test_continuation_frozen_network_sparse test_frozen_network_sparse.cpp)
phigamma_test(test_continuation_compression_path test_compression_path.cpp)
