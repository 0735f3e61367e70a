# The engine: plain C++, no third-party dependency.
add_library(gouge_dem
  critical_state.cpp
  dissipation_budget.cpp
  explicit_stability.cpp
  force_evaluation.cpp
  linked_cells.cpp
  neighbor_list.cpp
  packing.cpp
  protocol.cpp
  scene.cpp
  shear_cell.cpp
  snapshot.cpp
  thread_schedule.cpp)
target_include_directories(gouge_dem PUBLIC ${GOUGE_INCLUDE_DIRS})
target_link_libraries(gouge_dem PUBLIC gouge_stats PRIVATE gouge_warnings)
# Threads and vectorised loops through OpenMP (docs/performance.md). Vectorised square
# roots need errno left alone; nothing here reads errno.
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(gouge_dem PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(gouge_dem PRIVATE -fno-math-errno)
# The step loop is the hot spot of every run: FMA and wide registers measured ~1.2x.
# Results are then specific to the CPU family (bit-identical resume holds on the same
# machine); GOUGE_NATIVE=OFF gives portable binaries.
if(GOUGE_NATIVE)
  target_compile_options(gouge_dem PRIVATE -march=native)
endif()

# Output at the edges: HDF5 run files and checkpoints, VTK snapshots.
add_library(gouge_dem_io io/run_file.cpp io/lammps_deck.cpp io/lammps_import.cpp)
target_link_libraries(gouge_dem_io PUBLIC gouge_dem gouge_hdf5 PRIVATE gouge_warnings)
if(GOUGE_WITH_VTK)
  target_sources(gouge_dem_io PRIVATE io/vtk_snapshot.cpp)
  target_link_libraries(gouge_dem_io PRIVATE ${VTK_LIBRARIES})
  target_compile_definitions(gouge_dem_io PUBLIC GOUGE_WITH_VTK=1)
endif()

# Scene files through deal.II's ParameterHandler.
if(GOUGE_WITH_DEALII)
  add_library(gouge_dem_prm io/scene_prm.cpp)
  target_link_libraries(gouge_dem_prm PUBLIC gouge_dem gouge_prm PRIVATE gouge_dealii gouge_warnings)
endif()
