# The complete example of docs/library.md, built against the installed t3tune package (CTest: library_guide).
cmake_minimum_required(VERSION 3.18)
project(my_robot CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(t3tune REQUIRED)
add_executable(my_robot my_robot.cpp)
target_link_libraries(my_robot PRIVATE t3tune::t3tune)
