// A library the test MPI module needs (tests/mpi_launcher/module.cpp): the test leaves it out
// of the module's folder, so that dlopen fails on a missing dependency as with a missing libmpi.
extern "C" __attribute__((visibility("default"))) int swimcont_test_mpi_dependency_status() { return 42; }
