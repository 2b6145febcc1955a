# terra::bevameter: soil identification from bevameter curves — the Bekker, Janosi and Mohr–Coulomb
# fits, the fitted laws evaluated, the soil file (through terra::io's writer), and a real
# bevameter's CSV files (terra/bevameter/{fit,data}.hpp). No DEM: the virtual bevameter
# (src/dem/bevameter.cpp) calls it with its DEM curves.
add_library(terra_bevameter STATIC fit.cpp data.cpp)
add_library(terra::bevameter ALIAS terra_bevameter)
set_target_properties(terra_bevameter PROPERTIES EXPORT_NAME bevameter POSITION_INDEPENDENT_CODE ON)
target_link_libraries(terra_bevameter PUBLIC terra_model PRIVATE terra_io Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                                                                 $<BUILD_INTERFACE:terra_warnings>)
