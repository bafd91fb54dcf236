# A test model (it fails on purpose): built for the test suite, not installed.
swimcont_add_model(swimcont_model_failing_oscillator NAME failing_oscillator SOURCES failing_oscillator.cpp TEST_ONLY)
