# Continuum tests. Own GoogleTest main with MPI_InitFinalize (no gtest_main).
# Labels: fast (kernels, parameters, CLI), physics (closed-form verification,
# softening bands), regression (example scene at reduced size), mpi (2 ranks).
include(GoogleTest)

set(GOUGE_MPIEXEC_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
find_program(GOUGE_MPIEXEC NAMES mpirun mpiexec REQUIRED)

function(gouge_continuum_test name label)
  add_executable(${name} main.cpp ${ARGN})
  deal_ii_setup_target(${name})
  target_link_libraries(${name} gouge_continuum GTest::gtest gouge_warnings)
  # Only the first variable of ENVIRONMENT reaches the tests: CMake 3.25's
  # gtest_discover_tests splits list values (cmake_parse_arguments drops the
  # escapes). Harmless here: main.cpp caps the threads at 1 itself and the
  # tests that read files get GOUGE_SOURCE_DIR as a compile definition.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${label}" ENVIRONMENT "${GOUGE_MPIEXEC_ENV};DEAL_II_NUM_THREADS=1;GOUGE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# The deal.II-free part alone (gouge_continuum_core): built without deal.II's
# include path or libraries and without MPI_InitFinalize, which proves the
# split; fast_core_headers.cpp also fails to compile if a core header pulls
# deal.II in.
gouge_add_test(NAME continuum_core_tests LABELS fast
  SOURCES fast_core_headers.cpp fast_cosserat_elasticity.cpp fast_cosserat_plasticity.cpp
          fast_constitutive_law.cpp fast_closed_form.cpp fast_band_width.cpp fast_fe_hdf5.cpp
          fast_profile_fields.cpp fast_critical_state.cpp
  LIBS gouge_continuum_core)
# Prints the profiles table of docs/data-format-fe.md (fast_profile_fields.cpp
# checks that the doc holds it).
add_executable(print_fe_profile_table print_fe_profile_table.cpp)
target_link_libraries(print_fe_profile_table PRIVATE gouge_continuum_core gouge_warnings)

# The rest needs the deal.II model.
if(NOT GOUGE_WITH_CONTINUUM)
  return()
endif()

gouge_continuum_test(continuum_unit_tests fast fast_parameters.cpp fast_scene_reduction.cpp)
target_compile_definitions(continuum_unit_tests PRIVATE GOUGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gouge_continuum_test(continuum_physics_tests physics
  physics_elastic_shear_layer.cpp physics_softening_band.cpp physics_load_step_failure.cpp physics_column.cpp
  physics_fe_extremes.cpp)
target_compile_definitions(continuum_physics_tests PRIVATE GOUGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gouge_continuum_test(continuum_regression_tests regression regression_scenes.cpp)
target_compile_definitions(continuum_regression_tests PRIVATE GOUGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Serial and two-rank runs of the same problem in one executable (mpi_serial_equals_two_ranks.cpp).
add_executable(continuum_mpi_tests main.cpp mpi_serial_equals_two_ranks.cpp)
deal_ii_setup_target(continuum_mpi_tests)
target_link_libraries(continuum_mpi_tests gouge_continuum GTest::gtest gouge_warnings)
add_test(NAME continuum.mpi.serial_equals_two_ranks
  COMMAND ${GOUGE_MPIEXEC} -np 2 --oversubscribe $<TARGET_FILE:continuum_mpi_tests>)
set_tests_properties(continuum.mpi.serial_equals_two_ranks PROPERTIES LABELS "mpi"
  ENVIRONMENT "${GOUGE_MPIEXEC_ENV};DEAL_II_NUM_THREADS=1" TIMEOUT 300)

# Command line: `gouge fe` through the same fe_main.
add_executable(gouge_fe_driver fe_driver.cpp)
deal_ii_setup_target(gouge_fe_driver)
target_link_libraries(gouge_fe_driver gouge_cli_fe gouge_warnings)

set(INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect_output.sh)
# expect_output.sh EXPECTED_RC REGEX command... : exit code and message both checked.
function(gouge_fe_cli_test name rc regex)
  add_test(NAME continuum.cli.${name} COMMAND sh ${EXPECT} ${rc} "${regex}" $<TARGET_FILE:gouge_fe_driver> ${ARGN})
  set_tests_properties(continuum.cli.${name} PROPERTIES LABELS "fast"
    ENVIRONMENT "${GOUGE_MPIEXEC_ENV};DEAL_II_NUM_THREADS=1" TIMEOUT 120)
endfunction()
gouge_fe_cli_test(poisson_half 2 "value 0.5 for the entry named Poisson ratio.*Double -1...0.4999" ${INPUTS}/poisson_half.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
gouge_fe_cli_test(negative_shear_modulus 2 "value -1 for the entry named Shear modulus.*Double 1e-50...1e\\+50" ${INPUTS}/negative_shear_modulus.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
gouge_fe_cli_test(zero_internal_length 2 "value 0 for the entry named Internal length.*Double 1e-50...1e\\+50" ${INPUTS}/zero_internal_length.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
gouge_fe_cli_test(pattern_violation 2 "Line <3>.*95.*Friction angle.*Double 0...89" ${INPUTS}/friction_angle_out_of_range.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_out)
gouge_fe_cli_test(coarse_mesh_warns 0 "warning: mesh too coarse to resolve the internal length" ${INPUTS}/coarse_mesh.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_coarse)
gouge_fe_cli_test(print_parameters 0 "subsection Plasticity.*Invariant weight a1" --print-parameters)
# Issue 27: the printed file shows each entry's range; in-range values that
# overflowed, divided by zero or were subnormal are refused by name (exit 2).
gouge_fe_cli_test(print_parameters_ranges 0 "Allowed: \\[1e-50, 1e50\\].*set Top velocity" --print-parameters)
gouge_fe_cli_test(pressure_overflow 2 "value 1e308 for the entry named Normal pressure.*Double 0...1e\\+50" ${INPUTS}/coarse_mesh.prm --set "Loading/Normal pressure=1e308" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_extreme)
gouge_fe_cli_test(top_velocity_zero 2 "value 0 for the entry named Top velocity.*Double 1e-50...1e\\+50" ${INPUTS}/coarse_mesh.prm --set "Loading/Top velocity=0" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_extreme)
gouge_fe_cli_test(huge_shear_modulus 2 "value 1e308 for the entry named Shear modulus" ${INPUTS}/coarse_mesh.prm --set "Material/Shear modulus=1e308" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_extreme)
gouge_fe_cli_test(dilatancy_subnormal 2 "'Plasticity/Dilatancy angle' = 1e-320: a double cannot hold it.*\\[0, 89\\] degrees" ${INPUTS}/coarse_mesh.prm --set "Plasticity/Dilatancy angle=1e-320" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_extreme)
gouge_fe_cli_test(cohesion_subnormal 2 "'Plasticity/Cohesion' = 1e-320: a double cannot hold it.*allowed range \\[0, 1e50\\]" ${INPUTS}/coarse_mesh.prm --set "Plasticity/Cohesion=1e-320" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_extreme)
# A step that is cut and recovers: one line of ours, no KINSOL text, exit 0.
add_test(NAME continuum.cli.recovered_step_is_one_line COMMAND sh ${EXPECT} 0 "shear step 1 cut to 1/2 of its nominal size.*completed" --absent "KINSOL ERROR|TimerOutput objects" $<TARGET_FILE:gouge_fe_driver> ${INPUTS}/singular_tangent_recovers.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_recovers)
set_tests_properties(continuum.cli.recovered_step_is_one_line PROPERTIES LABELS "fast"
  ENVIRONMENT "${GOUGE_MPIEXEC_ENV};DEAL_II_NUM_THREADS=1" TIMEOUT 120)
gouge_fe_cli_test(no_scene 2 "no scene file given")
gouge_fe_cli_test(tiny_internal_length_warns 0 "gouge fe: warning: internal length l = 0.000125 is below the element size h = 0.125: a shear band will be mesh dependent" ${INPUTS}/tiny_internal_length.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_tiny_length)
gouge_fe_cli_test(strong_softening_stops 3 "shear step 1, cut level 3, .*residual .*last converged state" ${INPUTS}/strong_softening.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_softening)
gouge_fe_cli_test(step_cuts_exhausted 3 "did not converge after 2 step cuts.*last converged state" ${INPUTS}/cannot_converge.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_fail)
# A stop is our message alone: no KINSOL text, no TimerOutput note of an uncaught exception.
add_test(NAME continuum.cli.stop_without_solver_chatter COMMAND sh ${EXPECT} 3 "did not converge after 2 step cuts" --absent "KINSOL ERROR|TimerOutput objects" $<TARGET_FILE:gouge_fe_driver> ${INPUTS}/cannot_converge.prm --output ${CMAKE_CURRENT_BINARY_DIR}/cli_fail_quiet)
set_tests_properties(continuum.cli.stop_without_solver_chatter PROPERTIES LABELS "fast"
  ENVIRONMENT "${GOUGE_MPIEXEC_ENV};DEAL_II_NUM_THREADS=1" TIMEOUT 120)
# --set overrides entries of the scene file, checked like a line of it.
gouge_fe_cli_test(set_applies_and_is_validated 2 "'Loading/Normal pressure' = 1e10: outside the allowed range \\[0, 1e6\\] with 'Material/Shear modulus' = 1" ${INPUTS}/coarse_mesh.prm --set "Loading/Normal pressure=1e10" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_set)
gouge_fe_cli_test(set_pattern_violation 2 "Friction angle.*95" ${INPUTS}/coarse_mesh.prm --set "Plasticity/Friction angle=95" --output ${CMAKE_CURRENT_BINARY_DIR}/cli_set)
gouge_fe_cli_test(set_malformed 2 "expected 'Section/Entry name=value'" ${INPUTS}/coarse_mesh.prm --set "Poisson ratio 0.3")
gouge_fe_cli_test(help 0 "usage: gouge fe SCENE.prm.*--set.*--print-parameters.*Exit codes:.* 3 stopped" --help)
