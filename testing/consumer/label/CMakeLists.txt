# A program that links foothold::label, built against the installed package. find_package without
# COMPONENTS: every installed component, so this also checks that the full package loads.
cmake_minimum_required(VERSION 3.25)
project(foothold_label_consumer LANGUAGES CXX)
find_package(foothold 0.1 REQUIRED)
add_executable(label_consumer main.cc)
target_link_libraries(label_consumer PRIVATE foothold::label)
