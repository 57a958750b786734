# Tests of src/analysis (issue 6, acceptance 2: the scaling fit recovers known parameters).
phigamma_test(test_analysis_scaling_fit test_scaling_fit.cpp)
