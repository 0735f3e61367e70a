# The `gouge` command line: one small library per command, so that tests drive each
# in-process, over one argument helper (command_line.hpp). cg needs neither deal.II
# nor the parameter files; dem and sweep need the parameter files; fe the FE model.
add_library(gouge_command_line command_line.cpp)
target_include_directories(gouge_command_line PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gouge_command_line PRIVATE gouge_warnings)

set(gouge_commands)
if(GOUGE_WITH_DEM)
  add_library(gouge_cli_cg cg_command.cpp)
  target_link_libraries(gouge_cli_cg PUBLIC gouge_homogenization PRIVATE gouge_command_line gouge_warnings)
  list(APPEND gouge_commands gouge_cli_cg)
endif()
if(TARGET gouge_coupling AND TARGET gouge_homogenization)
  add_library(gouge_cli_compare compare_command.cpp)
  target_link_libraries(gouge_cli_compare PUBLIC gouge_coupling gouge_homogenization gouge_continuum_core
    PRIVATE gouge_command_line gouge_warnings)
  list(APPEND gouge_commands gouge_cli_compare)
endif()
if(TARGET gouge_calibration)
  add_library(gouge_cli_calibrate calibrate_command.cpp)
  target_link_libraries(gouge_cli_calibrate PUBLIC gouge_calibration PRIVATE gouge_command_line gouge_warnings)
  list(APPEND gouge_commands gouge_cli_calibrate)
endif()
if(GOUGE_WITH_DEM AND GOUGE_WITH_DEALII)
  # The measured error models, compiled in from the table scripts/accuracy_tables.py
  # writes; editing the table reconfigures.
  set(error_model_csv ${PROJECT_SOURCE_DIR}/docs/accuracy/error_model.csv)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${error_model_csv})
  file(READ ${error_model_csv} GOUGE_ERROR_MODEL_CSV)
  configure_file(error_model_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/error_model_data.cpp @ONLY)
  add_library(gouge_error_model error_model.cpp ${CMAKE_CURRENT_BINARY_DIR}/error_model_data.cpp)
  target_include_directories(gouge_error_model PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(gouge_error_model PUBLIC gouge_dem PRIVATE gouge_warnings)
  add_library(gouge_cli_advise advise_command.cpp)
  target_link_libraries(gouge_cli_advise PUBLIC gouge_error_model gouge_dem_prm PRIVATE gouge_command_line gouge_warnings)
  # The in-run fields join the DEM to homogenization here, in the app layer (dem/ may not
  # include homogenization/).
  add_library(gouge_cli_dem dem_command.cpp in_run_recorder.cpp)
  target_link_libraries(gouge_cli_dem PUBLIC gouge_dem_io gouge_dem_prm gouge_error_model gouge_homogenization
    PRIVATE gouge_command_line gouge_warnings)
  add_library(gouge_cli_lammps lammps_command.cpp)
  target_link_libraries(gouge_cli_lammps PUBLIC gouge_dem_io gouge_dem_prm PRIVATE gouge_command_line gouge_warnings)
  add_library(gouge_cli_sweep sweep_command.cpp)
  target_link_libraries(gouge_cli_sweep PUBLIC gouge_dem_io gouge_dem_prm
    PRIVATE gouge_command_line gouge_dealii MPI::MPI_C gouge_warnings)
  list(APPEND gouge_commands gouge_cli_dem gouge_cli_sweep gouge_cli_advise gouge_cli_lammps)
endif()
if(GOUGE_WITH_CONTINUUM)
  # deal_ii_setup_target takes the plain target_link_libraries signature.
  add_library(gouge_cli_fe fe_command.cpp)
  deal_ii_setup_target(gouge_cli_fe)
  target_link_libraries(gouge_cli_fe gouge_continuum gouge_command_line gouge_prm gouge_warnings)
endif()

# The executable needs the DEM commands; the FE model and the coupling join it when built.
if(TARGET gouge_cli_dem)
  add_executable(gouge gouge.cpp)
  target_link_libraries(gouge PRIVATE ${gouge_commands} gouge_command_line gouge_warnings)
  if(TARGET gouge_cli_fe)
    target_link_libraries(gouge PRIVATE gouge_cli_fe)
    target_compile_definitions(gouge PRIVATE GOUGE_WITH_CONTINUUM=1)
  endif()
  if(TARGET gouge_cli_calibrate)
    target_compile_definitions(gouge PRIVATE GOUGE_WITH_COUPLING=1)
  endif()
  if(GOUGE_WITH_VTK)
    vtk_module_autoinit(TARGETS gouge_cli_dem gouge_cli_cg gouge MODULES ${VTK_LIBRARIES})
  endif()
endif()
