# Coarse-graining tests. The physics and regression tiers share one DEM run, made on
# first use in this build folder (cg_helpers.cpp) and remade when the tests relink.
set(cg_helpers ${CMAKE_CURRENT_SOURCE_DIR}/cg_helpers.cpp)
gouge_add_test(NAME cg_fast_tests LABELS fast
  SOURCES fast_kernels.cpp fast_synthetic.cpp fast_bad_input.cpp fast_docs.cpp fast_fields_file.cpp fast_profile_noise.cpp fast_field_selection.cpp ${cg_helpers} LIBS gouge_homogenization gouge_cli_cg)
gouge_add_test(NAME cg_physics_tests LABELS physics
  SOURCES physics_packing.cpp ${cg_helpers} LIBS gouge_homogenization gouge_cli_cg)
gouge_add_test(NAME cg_regression_tests LABELS regression
  SOURCES regression_command.cpp ${cg_helpers} LIBS gouge_homogenization gouge_cli_cg)
foreach(t cg_fast_tests cg_physics_tests cg_regression_tests)
  target_compile_definitions(${t} PRIVATE GOUGE_CG_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endforeach()
# The in-run fields against the plates (each test runs its own reduced quick scene).
gouge_add_test(NAME cg_in_run_physics_tests LABELS physics
  SOURCES physics_in_run_fields.cpp LIBS gouge_homogenization gouge_dem)
gouge_add_test(NAME cg_in_run_regression_tests LABELS regression
  SOURCES regression_in_run_resume.cpp LIBS gouge_homogenization gouge_dem_io)
