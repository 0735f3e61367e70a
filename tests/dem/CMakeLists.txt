# Engine tests: no dependency beyond the engine itself.
file(GLOB engine_fast_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fast_*.cpp)
file(GLOB engine_physics_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics_*.cpp)
if(engine_fast_sources)
  gouge_add_test(NAME dem_fast_tests LABELS fast SOURCES ${engine_fast_sources} LIBS gouge_dem)
endif()
if(engine_physics_sources)
  gouge_add_test(NAME dem_physics_tests LABELS physics SOURCES ${engine_physics_sources} LIBS gouge_dem)
  add_dependencies(gouge_fast_tests dem_physics_tests)  # its Threads tests run with the sanitizers
endif()
