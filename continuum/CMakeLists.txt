# gouge_continuum_core: the continuum model's plain C++ part, no deal.II: the
# constitutive laws and the material object, the closed-form layer, the
# band-width measure, the records of a run and the fe.h5 writer and reader
# (through the project's HDF5 layer). Later stages (calibration, comparison)
# read fe.h5 and evaluate the law with this library alone.
add_library(gouge_continuum_core
  cosserat_elasticity.cpp
  cosserat_plasticity.cpp
  constitutive_law.cpp
  closed_form_shear_layer.cpp
  band_width.cpp
  profile_fields.cpp
  fe_records.cpp
  fe_hdf5.cpp
  fe_hdf5_reader.cpp
  cosserat_column.cpp
  void_ratio_profile.cpp)
target_include_directories(gouge_continuum_core PUBLIC ${GOUGE_INCLUDE_DIRS})
# LAPACK's banded LU (dgbsv) for the column's Newton solves.
find_package(LAPACK REQUIRED)
target_link_libraries(gouge_continuum_core PUBLIC gouge_hdf5 PRIVATE LAPACK::LAPACK gouge_warnings)

# gouge_continuum: the deal.II plane-strain Cosserat FE model of the shear
# layer. Split in several translation units (a deal.II file costs ~30 s and
# 1.7 GB to compile).
if(GOUGE_WITH_CONTINUUM)
  add_library(gouge_continuum
    shear_layer_parameters.cpp
    shear_layer_setup.cpp
    shear_layer_assembly.cpp
    shear_layer_solve.cpp
    shear_layer_run.cpp
    fe_output.cpp)
  target_include_directories(gouge_continuum PUBLIC ${GOUGE_INCLUDE_DIRS})
  # deal_ii_setup_target uses the plain target_link_libraries signature, so
  # every link of this target uses it too (CMake forbids mixing): gouge_warnings
  # is an INTERFACE target of compile options only.
  deal_ii_setup_target(gouge_continuum)
  target_link_libraries(gouge_continuum gouge_continuum_core gouge_warnings MPI::MPI_C)
endif()
