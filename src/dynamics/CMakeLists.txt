# terra::vehicle: the vehicle cases of terra launch and terra brake and their reports
# (terra/dynamics/cases.hpp) over the header-only terra::dynamics.
add_library(terra_vehicle STATIC cases.cpp)
add_library(terra::vehicle ALIAS terra_vehicle)
set_target_properties(terra_vehicle PROPERTIES EXPORT_NAME vehicle POSITION_INDEPENDENT_CODE ON)
target_include_directories(terra_vehicle PRIVATE ${PROJECT_SOURCE_DIR}/src)  # common/json.hpp
target_link_libraries(terra_vehicle PUBLIC terra_dynamics PRIVATE fmt::fmt nlohmann_json::nlohmann_json $<BUILD_INTERFACE:terra_warnings>)
