# The HDF5 layer every writer and reader of the project shares (io/hdf5_file.hpp):
# the DEM's run files and checkpoints, the continuum fields and the FE model's fe.h5.
# Also the output folder's lock (output_lock.hpp) that gouge dem and gouge sweep hold.
add_library(gouge_hdf5 hdf5_file.cpp run_identity.cpp output_lock.cpp)
target_include_directories(gouge_hdf5 PUBLIC ${GOUGE_INCLUDE_DIRS})
target_link_libraries(gouge_hdf5 PUBLIC HDF5::HDF5 MPI::MPI_C PRIVATE gouge_warnings)

# Parameter files through deal.II's ParameterHandler: --set overrides and deal.II's
# messages made readable, for every command that reads a parameter file.
if(GOUGE_WITH_DEALII)
  add_library(gouge_prm parameter_override.cpp parameter_binding.cpp)
  target_include_directories(gouge_prm PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(gouge_prm PUBLIC gouge_dealii PRIVATE gouge_warnings)
endif()
