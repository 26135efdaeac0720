# A project outside mbtrack that uses its installed package (tests/consumer/run.sh builds it).
cmake_minimum_required(VERSION 3.25)
project(mbtrack_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mbtrack 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE mbtrack::mbtrack)
