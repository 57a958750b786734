# Tests of src/ensemble (issue 6).
phigamma_test(test_ensemble_modulus_split test_modulus_split.cpp)
phigamma_test(test_ensemble_statistics test_ensemble_statistics.cpp)
