# The C++ example, a project of its own that uses an installed podia:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/podia/is/installed
#   cmake --build build-examples && ./build-examples/ensemble
cmake_minimum_required(VERSION 3.20)
project(podia_examples LANGUAGES CXX)
find_package(podia REQUIRED)
add_executable(ensemble ensemble.cpp)
target_link_libraries(ensemble PRIVATE podia::podia)
add_executable(limits limits.cpp)
target_link_libraries(limits PRIVATE podia::podia)
