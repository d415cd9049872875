# An out-of-tree project that builds a component against the installed Lineup SDK.
cmake_minimum_required(VERSION 3.25)
project(lineup_out_of_tree LANGUAGES CXX)
find_package(lineup REQUIRED)
lineup_add_component(greeter SOURCES greeter.cpp)
