# A tiny project built against the installed t3tune package (run by the install_consumer CTest test).
cmake_minimum_required(VERSION 3.18)
project(t3tune_install_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(t3tune REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE t3tune::t3tune)
