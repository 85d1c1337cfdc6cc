# A separate project that uses an installed polyfab: find_package(polyfab CONFIG).
cmake_minimum_required(VERSION 3.20)
project(polyfab_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(polyfab CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE polyfab::polyfab)
