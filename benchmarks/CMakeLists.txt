# Benchmarks (Release, not part of ctest): see doc/performance.md.
find_package(benchmark REQUIRED)
add_executable(bench_kernels bench_kernels.cc)
target_link_libraries(bench_kernels clbc_model benchmark::benchmark)
target_compile_options(bench_kernels PRIVATE ${CLBC_PLAIN_FLAGS})
