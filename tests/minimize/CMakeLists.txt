# Tests of src/minimize.
phigamma_test(test_minimize_fire test_fire.cpp)
phigamma_test(test_minimize_newton test_newton.cpp)
phigamma_test(test_minimize_relax test_relax.cpp)
phigamma_test(test_minimize_slides test_slides.cpp)
phigamma_test(test_minimize_saddle_step test_saddle_step.cpp)
phigamma_test(test_minimize_trust_region test_trust_region.cpp)
