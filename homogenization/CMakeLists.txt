# Coarse-graining of DEM runs onto grids and profiles (kernel x coordinates x time
# window). Needs the DEM's run-file reader and HDF5; VTK only for the .vti output.
add_library(gouge_homogenization
  kernel.cpp
  discrete_quantities.cpp
  field_sums.cpp
  fields.cpp
  time_window.cpp
  run_input.cpp
  coarse_grain.cpp
  profile_noise.cpp
  fields_hdf5.cpp
  in_run_fields.cpp
  in_run_fields_hdf5.cpp
  profile_csv.cpp)
target_include_directories(gouge_homogenization PUBLIC ${GOUGE_INCLUDE_DIRS})
target_link_libraries(gouge_homogenization PUBLIC gouge_dem_io gouge_hdf5 HDF5::HDF5 PRIVATE gouge_warnings)
if(GOUGE_WITH_VTK)
  target_sources(gouge_homogenization PRIVATE fields_vtk.cpp)
  target_link_libraries(gouge_homogenization PRIVATE ${VTK_LIBRARIES})
endif()
