# A program that links foothold::planning and reads the shipped robots and weights, built against an
# installed package that was moved after `cmake --install` (testing/consumer/CMakeLists.txt).
cmake_minimum_required(VERSION 3.25)
project(foothold_relocated_consumer LANGUAGES CXX)
find_package(foothold 0.1 REQUIRED COMPONENTS planning)
add_executable(relocated_consumer main.cc)
target_link_libraries(relocated_consumer PRIVATE foothold::planning)
