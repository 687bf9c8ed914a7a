# A downstream project: only find_package(ncsfm CONFIG) and ncsfm::ncsfm.
cmake_minimum_required(VERSION 3.16)
project(ncsfm_consumer LANGUAGES CXX)
find_package(ncsfm CONFIG REQUIRED)
add_executable(ncsfm_consumer main.cc)
target_link_libraries(ncsfm_consumer PRIVATE ncsfm::ncsfm)
