# Tests of src/protocols. The 20-seed N = 64 ensembles and the N = 64 circulo-line compressions
# are in the slow-labelled binary.
phigamma_test(test_protocols_initial_condition test_initial_condition.cpp)
phigamma_test(test_protocols_compression test_compression.cpp)
phigamma_slow_test(test_protocols_compression_slow test_compression_slow.cpp)
