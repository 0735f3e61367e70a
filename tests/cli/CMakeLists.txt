# Tests of the output layer and the gouge command line, driven in-process.
gouge_add_test(NAME cli_fast_tests LABELS fast
  SOURCES fast_io.cpp fast_bad_input.cpp fast_command_line.cpp fast_reliability.cpp fast_corrupt_checkpoint.cpp fast_lammps.cpp
  cli_helpers.cpp
  LIBS gouge_cli_dem gouge_cli_cg gouge_command_line)
gouge_add_test(NAME cli_advise_tests LABELS fast SOURCES fast_advise.cpp LIBS gouge_cli_advise)
gouge_add_test(NAME cli_resume_tests LABELS regression
  SOURCES regression_resume.cpp regression_paper_scene.cpp regression_rolling_resistance.cpp cli_helpers.cpp LIBS gouge_cli_dem gouge_cli_cg)
# The DEM at the edges of its parameter space (docs/stability.md), fast versions of
# scripts/stability_matrix.py.
gouge_add_test(NAME cli_extremes_tests LABELS regression
  SOURCES regression_extremes.cpp cli_helpers.cpp LIBS gouge_cli_dem gouge_cli_cg)
# The quick scene runs once for all its checks.
gouge_add_test(NAME cli_quick_scene_test WHOLE LABELS regression
  SOURCES regression_quick_scene.cpp cli_helpers.cpp LIBS gouge_cli_dem gouge_cli_cg)

# gouge sweep end to end, serially and spread over two MPI ranks.
add_test(NAME sweep_tiny COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_tiny PROPERTIES LABELS regression)
add_test(NAME sweep_tiny_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR} mpi)
set_tests_properties(sweep_tiny_mpi PROPERTIES LABELS "regression;mpi")

# gouge calibrate end to end; one small run for all its cases.
if(TARGET gouge_cli_calibrate)
  gouge_add_test(NAME cli_calibrate_test WHOLE COST 210 LABELS regression
    SOURCES regression_calibrate.cpp cli_helpers.cpp LIBS gouge_cli_dem gouge_cli_cg gouge_cli_calibrate gouge_hdf5)
  # With the FE model built, the calibrated scene is read as gouge fe reads it.
  if(TARGET gouge_continuum)
    target_link_libraries(cli_calibrate_test PRIVATE gouge_continuum)
    target_compile_definitions(cli_calibrate_test PRIVATE GOUGE_TEST_FE_SCENE=1)
  endif()
  # The calibrated parameters' reference is gouge calibrate's own, bounds included.
  add_test(NAME Docs.CalibrateParameterReferenceIsCurrent
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_parameters_test.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Docs.CalibrateParameterReferenceIsCurrent PROPERTIES LABELS fast)
endif()

# The paper's study in its --quick mode on a reduced cell (scripts/reproduce_paper.sh).
add_test(NAME paper_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paper_quick_test.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
set_tests_properties(paper_quick PROPERTIES LABELS regression COST 30)
# scripts/transfer_test.sh on small cells: the coupling's transfer test end to end.
add_test(NAME transfer_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/transfer_quick_test.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
set_tests_properties(transfer_quick PROPERTIES LABELS regression COST 110)

# Files and processes (docs/stability.md): writes failing at a file-size limit and on a
# full disk (skipped where tmpfs cannot be mounted), one writer per folder, a sweep's
# runs ending with it.
foreach(mode writes disk-full processes)
  add_test(NAME reliability_${mode} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh $<TARGET_FILE:gouge>
    ${PROJECT_SOURCE_DIR} ${mode})
  set_tests_properties(reliability_${mode} PROPERTIES LABELS fast SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()
if(GOUGE_WITH_CONTINUUM)
  add_test(NAME reliability_fe-input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.sh $<TARGET_FILE:gouge>
    ${PROJECT_SOURCE_DIR} fe-input)
  set_tests_properties(reliability_fe-input PROPERTIES LABELS fast)
endif()

# The Python reader (python/gouge) on a small run, its fields and an FE run gouge makes.
if(TARGET gouge_continuum)
  add_test(NAME python_reader
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/scripts/test_python_reader.py $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_reader PROPERTIES LABELS regression)
endif()

# The LAMMPS bridge (docs/lammps.md): both engines on one 400-disk scene, rotating and
# non-rotating; skipped (77) where lmp is not installed.
add_test(NAME lammps_bridge COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lammps_test.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
set_tests_properties(lammps_bridge PROPERTIES LABELS regression SKIP_RETURN_CODE 77 COST 180)
