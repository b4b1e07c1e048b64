# A user's project: finds an installed safedock and links it.
cmake_minimum_required(VERSION 3.25)
project(safedock_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(safedock REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE safedock::safedock)
