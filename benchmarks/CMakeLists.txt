find_package(benchmark REQUIRED)
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE cutfold benchmark::benchmark Eigen3::Eigen
                      ${MPFR_LIBRARY} ${GMPXX_LIBRARY} ${GMP_LIBRARY})
