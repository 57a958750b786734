# Tests of src/analysis (issue 6, acceptance 2: the scaling fit recovers known parameters).
phigamma_test(test_analysis_scaling_fit test_scaling_fit.cpp)
# The root finder of event location (issue 5: Newton on the test functions' rates).
phigamma_test(test_analysis_root_bracket test_root_bracket.cpp)
