# lethe-style application tests: <name>.prm run by clbc, its file "output"
# (Output/Regression file) compared with <name>.output by numdiff.
# These are change detectors, not validation: each expected <name>.output
# was produced by clbc itself (the revision is in the first line of
# <name>.prm), so they only catch changes of the fixed-format key results.
# The physics is validated against independent values in tests/checks/.
# The file names stay as they are: deal_ii_pickup_tests derives the test
# names and the .output files from them.
set(TEST_TARGET clbc)
set(DEAL_II_MPIEXEC_PREFLAGS --allow-run-as-root --oversubscribe)
deal_ii_pickup_tests()
get_directory_property(CLBC_APP_TESTS TESTS)
clbc_private_tmpdir(${CLBC_APP_TESTS})
