# The observation operator and gouge compare need the DEM stages (fields.h5).
set(coupling_fast_sources fast_band_width.cpp)
set(coupling_fast_libs gouge_coupling)
if(TARGET gouge_cli_compare)
  list(APPEND coupling_fast_sources fast_observation.cpp fast_compare.cpp)
  list(APPEND coupling_fast_libs gouge_cli_compare)
endif()
gouge_add_test(NAME coupling_fast_tests LABELS fast SOURCES ${coupling_fast_sources} LIBS ${coupling_fast_libs})
if(TARGET gouge_calibration)
  gouge_add_test(NAME coupling_calibration_fast_tests LABELS fast SOURCES fast_calibration.cpp LIBS gouge_calibration)
  # The round trips and the law choice: 1 to 2.5 minutes a case (COST: tests/CMakeLists.txt).
  gouge_add_test(NAME coupling_physics_tests COST 120 LABELS physics SOURCES physics_calibration.cpp physics_law_choice.cpp round_trip.cpp LIBS gouge_calibration)
endif()
# gouge compare end to end on small DEM and FE runs (about 25 s).
if(TARGET gouge AND TARGET gouge_cli_fe AND TARGET gouge_cli_compare)
  add_test(NAME coupling_compare_regression
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/regression_compare.sh $<TARGET_FILE:gouge> ${PROJECT_SOURCE_DIR})
  set_tests_properties(coupling_compare_regression PROPERTIES LABELS regression COST 20)
endif()
