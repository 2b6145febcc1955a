# terra::runtime: what every long run needs — durable writes (temporary, fsync, rename, fsync of the
# directory), the one deterministic job pool and the one keyed append-only result store.
add_library(terra_runtime STATIC durable.cpp jobs.cpp store.cpp)
add_library(terra::runtime ALIAS terra_runtime)
set_target_properties(terra_runtime PROPERTIES EXPORT_NAME runtime POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(terra_runtime PUBLIC terra_model Threads::Threads PRIVATE fmt::fmt $<BUILD_INTERFACE:terra_warnings>)
