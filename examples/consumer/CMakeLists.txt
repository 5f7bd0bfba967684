# A project of its own that uses an installed cutfold:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
# consumer: arrays in, certified map out (cutfold/cutfold.hpp, no CGAL);
# consumer_stages: the same through the stage-level API (cutfold/stages.hpp).
cmake_minimum_required(VERSION 3.20)
project(cutfold_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cutfold 0.2 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cutfold::cutfold)
add_executable(consumer_stages stages.cpp)
target_link_libraries(consumer_stages PRIVATE cutfold::cutfold)
# README.md's C++ quick start, as it stands there (a test compares the two).
add_executable(consumer_readme readme.cpp)
target_link_libraries(consumer_readme PRIVATE cutfold::cutfold)
