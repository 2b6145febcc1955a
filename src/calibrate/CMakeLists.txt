# terra::calibrate: experimental designs (steepest ascent, Box–Behnken, central composite, factorial),
# the quadratic response surface with its Design-Expert style ANOVA, desirability optimisation, and the
# closed loop (loop.cpp: path → design → fit → optimum → verification) with its resumable run store.
add_library(terra_calibrate STATIC design.cpp surface.cpp optimize.cpp runs.cpp store.cpp loop.cpp)
add_library(terra::calibrate ALIAS terra_calibrate)
set_target_properties(terra_calibrate PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(terra_calibrate PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
# src/common: header-only helpers shared inside the project (common/json.hpp)
target_include_directories(terra_calibrate PRIVATE ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)  # the loop's worker threads
target_link_libraries(terra_calibrate PUBLIC terra_model Eigen3::Eigen Threads::Threads PRIVATE terra_runtime GSL::gsl fmt::fmt terra_warnings)
