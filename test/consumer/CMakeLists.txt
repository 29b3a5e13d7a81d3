# A project outside ealio's tree that uses it the way a user would.
cmake_minimum_required(VERSION 3.16)
project(ealio_consumer LANGUAGES CXX)
find_package(ealio REQUIRED)
add_executable(ealio_consumer main.cc)
target_link_libraries(ealio_consumer PRIVATE ealio::ealio)
