include(GoogleTest)

# gouge_add_test(NAME name [WHOLE] [COST seconds] LABELS l1 [l2..] SOURCES s1 [s2..] LIBS lib1 [..])
# One GoogleTest executable; each test case becomes a CTest test with the labels.
# WHOLE registers the executable as one CTest test instead: for suites whose cases
# share one expensive run (a fixture that runs a scene once). COST: the seconds a case
# takes, so that `ctest -j` starts the long ones first on a checkout that has no timings
# of its own yet (CI's: without it they start in the order declared, and the last ones
# run alone on one core while the other idles).
# gouge_fast_tests builds what `ctest -L fast` and the Threads tests run, and no more:
# scripts/test_all.sh builds it in the sanitizer tree, where the other suites never run.
add_custom_target(gouge_fast_tests)
function(gouge_add_test)
  cmake_parse_arguments(T "WHOLE" "NAME;COST" "LABELS;SOURCES;LIBS" ${ARGN})
  set(cost)
  if(T_COST)
    set(cost COST ${T_COST})
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  if("fast" IN_LIST T_LABELS)
    add_dependencies(gouge_fast_tests ${T_NAME})
  endif()
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main gouge_warnings)
  if(T_WHOLE)
    add_test(NAME ${T_NAME} COMMAND ${T_NAME})
    set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}"
      ENVIRONMENT "GOUGE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${cost})
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST
      PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "GOUGE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${cost})
  endif()
endfunction()

if(TARGET gouge)
  add_dependencies(gouge_fast_tests gouge)  # the fast shell tests run it
endif()
if(GOUGE_WITH_DEM)
  add_subdirectory(dem)
  add_subdirectory(homogenization)
  if(GOUGE_WITH_DEALII)
    add_subdirectory(cli)
  endif()
endif()
if(GOUGE_WITH_DEM OR GOUGE_WITH_CONTINUUM)
  add_subdirectory(continuum)
endif()
if(TARGET gouge_coupling)
  add_subdirectory(coupling)
endif()

# The paper's figure scripts on synthetic runs with known values (scripts/paper_figures.py).
add_test(NAME paper_figures_scripts
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_paper_figures.py ${PROJECT_SOURCE_DIR})
set_tests_properties(paper_figures_scripts PROPERTIES LABELS fast)
# The transfer test's scene of a predicted cell (scripts/transfer_table.py).
add_test(NAME transfer_table_script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_transfer_table.py ${PROJECT_SOURCE_DIR})
set_tests_properties(transfer_table_script PROPERTIES LABELS fast)
# The fuzz tier's verdicts on a fake gouge that misbehaves in each way it must catch
# (tests/fuzz/fuzz.py; the tier itself runs in scripts/test_all.sh on the sanitizer build).
add_test(NAME fuzz_judge_script
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_fuzz_judge.py ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_judge_script PROPERTIES LABELS fast)

# The installed library as another project uses it: the engine alone without deal.II
# or Ceres, examples/downstream against it, every component of this build
# (tests/install/install_test.sh; docs/install.md). About a minute: it builds the engine.
if(TARGET gouge AND TARGET gouge_continuum AND TARGET gouge_calibration)
  add_test(NAME install_downstream
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/install_test)
  set_tests_properties(install_downstream PROPERTIES LABELS regression COST 60)
endif()
