# Tests of src/mechanics. N = 64 circulo-line cases and the N = 64 counting ensembles are slow.
phigamma_test(test_mechanics_linear_response test_linear_response.cpp)
phigamma_slow_test(test_mechanics_linear_response_slow test_linear_response_slow.cpp)
phigamma_test(test_mechanics_affine_modulus test_affine_modulus.cpp)
phigamma_test(test_mechanics_modes test_modes.cpp)
phigamma_slow_test(test_mechanics_modes_slow test_modes_slow.cpp)
phigamma_test(test_mechanics_rattlers test_rattlers.cpp)
phigamma_test(test_mechanics_gauged_sparse test_gauged_sparse.cpp)
phigamma_test(test_mechanics_modulus_report test_modulus_report.cpp)
