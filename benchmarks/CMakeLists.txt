# Benchmarks (Release, not part of ctest): see doc/performance.md.
find_package(benchmark REQUIRED)
add_executable(bench_kernels bench_kernels.cc)
target_link_libraries(bench_kernels clbc_model benchmark::benchmark)
target_compile_options(bench_kernels PRIVATE ${CLBC_PLAIN_FLAGS})

# the force loop on a Gmsh mesh inside the application's data structures
add_executable(bench_lattice bench_lattice.cc)
target_link_libraries(bench_lattice clbc_lib)
deal_ii_setup_target(bench_lattice)
set_source_files_properties(bench_lattice.cc PROPERTIES COMPILE_OPTIONS "-O3")

# one explicit step against the force loop alone (issue 5 point 10)
add_executable(bench_explicit_step bench_explicit_step.cc)
target_link_libraries(bench_explicit_step clbc_lib)
deal_ii_setup_target(bench_explicit_step)
set_source_files_properties(bench_explicit_step.cc PROPERTIES COMPILE_OPTIONS "-O3")

# the peer, side by side: the linear lattice as a LAMMPS system, and our step
# (issue 6 point 3; benchmarks/peer/run_lammps_comparison.py)
add_executable(bench_peer bench_peer.cc peer/lammps_data.cc)
target_include_directories(bench_peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_peer clbc_lib)
deal_ii_setup_target(bench_peer)
set_source_files_properties(bench_peer.cc peer/lammps_data.cc PROPERTIES COMPILE_OPTIONS "-O3")
