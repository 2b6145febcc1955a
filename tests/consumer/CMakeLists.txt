# A project that uses an installed terra, as a user would.
cmake_minimum_required(VERSION 3.25)
project(terra_consumer LANGUAGES C CXX)
find_package(terra 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE terra::model terra::io)
add_executable(runtime_consumer runtime_consumer.cpp)
target_link_libraries(runtime_consumer PRIVATE terra::runtime)
add_executable(c_consumer c_consumer.c)
target_link_libraries(c_consumer PRIVATE terra::c)
# Every other installed target, each called once (terra::dem when the installed terra has it).
add_executable(components_consumer components_consumer.cpp)
target_link_libraries(components_consumer PRIVATE terra::io terra::reference terra::autodiff terra::bevameter
                                                  terra::diagnose terra::calibrate terra::dynamics terra::vehicle)
if(TARGET terra::dem)
  target_link_libraries(components_consumer PRIVATE terra::dem terra::calibrate_repose)
  target_compile_definitions(components_consumer PRIVATE TERRA_CONSUMER_DEM)
endif()
