# lethe-style application tests: <name>.prm run by clbc, its file "output"
# (Output/Regression file) compared with <name>.output by numdiff.
set(TEST_TARGET clbc)
set(DEAL_II_MPIEXEC_PREFLAGS --allow-run-as-root --oversubscribe)
deal_ii_pickup_tests()
