# gouge_continuum: deal.II plane-strain Cosserat FE model of the shear layer.
# Split in several translation units (a deal.II file costs ~30 s and 1.7 GB to
# compile); the constitutive kernels are plain C++.
add_library(gouge_continuum
  cosserat_elasticity.cc
  cosserat_plasticity.cc
  closed_form_shear_layer.cc
  band_width.cc
  shear_layer_parameters.cc
  shear_layer_setup.cc
  shear_layer_assembly.cc
  shear_layer_solve.cc
  shear_layer_run.cc
  fe_output.cc
  fe_hdf5.cc
  fe_command.cc)
target_include_directories(gouge_continuum PUBLIC ${PROJECT_SOURCE_DIR})
# deal_ii_setup_target uses the plain target_link_libraries signature, so
# every link of this target uses it too (CMake forbids mixing): gouge_warnings
# is an INTERFACE target of compile options only.
deal_ii_setup_target(gouge_continuum)
if(TARGET HDF5::HDF5)
  set(_gouge_hdf5 HDF5::HDF5)
else()
  target_include_directories(gouge_continuum PUBLIC ${HDF5_INCLUDE_DIRS})
  set(_gouge_hdf5 ${HDF5_C_LIBRARIES})
endif()
target_link_libraries(gouge_continuum gouge_warnings gouge_hdf5 ${_gouge_hdf5} MPI::MPI_C)
