# A program outside the project that finds the installed otvec with find_package (the package
# test in tests/CMakeLists.txt installs, configures and builds it, then runs it).
cmake_minimum_required(VERSION 3.20)
project(otvec_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(otvec REQUIRED)
add_executable(otvec_consumer main.cpp)
target_link_libraries(otvec_consumer PRIVATE otvec::otvec)
