# PNG plots through PLplot's cairo driver (Debian: libplplot-dev, plplot-driver-cairo).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(terra_plot STATIC plot.cpp)
add_library(terra::plot ALIAS terra_plot)
target_include_directories(terra_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(terra_plot PUBLIC terra_model PRIVATE PkgConfig::PLPLOT terra_runtime fmt::fmt terra_warnings)
