# Calibration of the continuum from the DEM and comparison of the two (DESIGN.md,
# "Coupling contract"). It reads the other stages through their files only; what is
# here so far is plain C++.
add_library(gouge_coupling band_width.cpp)
target_include_directories(gouge_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gouge_coupling PRIVATE gouge_warnings)
