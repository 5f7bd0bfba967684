find_package(benchmark REQUIRED)
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE cutfold benchmark::benchmark Eigen3::Eigen
                      cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(bench_hard hard/bench_hard.cpp hard/hard_inputs.cpp)
target_include_directories(bench_hard PRIVATE hard)
target_link_libraries(bench_hard PRIVATE cutfold Eigen3::Eigen cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(bench_peer_maps peer_maps.cpp)
target_link_libraries(bench_peer_maps PRIVATE cutfold Eigen3::Eigen nlohmann_json::nlohmann_json
                      cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(bench_locate bench_locate.cpp)
target_link_libraries(bench_locate PRIVATE cutfold cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(bench_overlay bench_overlay.cpp)
target_link_libraries(bench_overlay PRIVATE cutfold_peer_overlay cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(bench_scaling bench_scaling.cpp)
target_link_libraries(bench_scaling PRIVATE cutfold cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(generate_plate generate_plate.cpp)
target_link_libraries(generate_plate PRIVATE cutfold cutfold::mpfr cutfold::gmpxx cutfold::gmp)

add_executable(bench_api bench_api.cpp)
target_link_libraries(bench_api PRIVATE cutfold cutfold::mpfr cutfold::gmpxx cutfold::gmp)
