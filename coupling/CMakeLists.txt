# Calibration of the continuum from the DEM and comparison of the two (DESIGN.md,
# "Coupling contract"). It reads the other stages through their files only, and uses
# the continuum's deal.II-free core (gouge_continuum_core), plain C++.
add_library(gouge_coupling band_width.cpp)
target_include_directories(gouge_coupling PUBLIC ${GOUGE_INCLUDE_DIRS})
target_link_libraries(gouge_coupling PUBLIC gouge_continuum_core PRIVATE gouge_warnings)
# The observation operator and `gouge compare` read fields.h5: with the DEM stages only.
if(TARGET gouge_homogenization)
  target_sources(gouge_coupling PRIVATE observation.cpp compare.cpp dem_run.cpp)
  target_link_libraries(gouge_coupling PUBLIC gouge_homogenization)
endif()

# The calibration: the column forward model in a Ceres least-squares fit (docs/coupling.md,
# "gouge calibrate"). A library of its own so that the comparison does not link Ceres.
if(TARGET gouge_homogenization)
  find_package(Ceres REQUIRED)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  add_library(gouge_calibration forward_model.cpp calibration.cpp calibration_output.cpp scene_check.cpp
              initial_state.cpp)
  target_link_libraries(gouge_calibration PUBLIC gouge_coupling gouge_homogenization gouge_hdf5 Ceres::ceres
                        PRIVATE Eigen3::Eigen gouge_warnings)
endif()
