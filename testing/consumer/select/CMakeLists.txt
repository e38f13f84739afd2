# A program that links only foothold::planning, built against the installed package.
cmake_minimum_required(VERSION 3.25)
project(foothold_select_consumer LANGUAGES CXX)
find_package(foothold 0.1 REQUIRED COMPONENTS planning)
add_executable(select_consumer main.cc)
target_link_libraries(select_consumer PRIVATE foothold::planning)
