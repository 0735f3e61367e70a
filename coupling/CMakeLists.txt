# Calibration of the continuum from the DEM and comparison of the two (DESIGN.md,
# "Coupling contract"). It reads the other stages through their files only, and uses
# the continuum's deal.II-free core (gouge_continuum_core), plain C++.
add_library(gouge_coupling band_width.cpp)
target_include_directories(gouge_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gouge_coupling PUBLIC gouge_continuum_core PRIVATE gouge_warnings)
