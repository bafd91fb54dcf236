# A test model with a known rotating orbit (tests/rotating_orbit_test.cpp): built for the test suite, not installed.
swimcont_add_model(swimcont_model_phase_oscillator NAME phase_oscillator SOURCES phase_oscillator.cpp TEST_ONLY)
