# What `cmake --install` puts under the prefix: the libraries of each component, their
# headers under include/gouge, the gouge command, and lib/cmake/Gouge with
# GougeConfig.cmake, so that another project writes
#   find_package(Gouge 0.2 REQUIRED COMPONENTS dem homogenization)
#   target_link_libraries(app PRIVATE Gouge::dem Gouge::homogenization)
# Each component is an export set of its own, loaded only when asked for, with only its
# own dependencies found (docs/install.md).
include(CMakePackageConfigHelpers)
set(GOUGE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Gouge)

# A component's public name for a target made of several libraries.
function(gouge_component_target name)
  add_library(gouge_component_${name} INTERFACE)
  target_link_libraries(gouge_component_${name} INTERFACE ${ARGN})
  set_target_properties(gouge_component_${name} PROPERTIES EXPORT_NAME ${name})
endfunction()

# gouge_install_component(name targets...): the libraries, exported as Gouge::<EXPORT_NAME>.
set(GOUGE_INSTALLED_COMPONENTS)
function(gouge_install_component name)
  install(TARGETS ${ARGN} EXPORT Gouge_${name}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT Gouge_${name} NAMESPACE Gouge:: FILE Gouge_${name}Targets.cmake DESTINATION ${GOUGE_CMAKE_DIR})
  set(GOUGE_INSTALLED_COMPONENTS ${GOUGE_INSTALLED_COMPONENTS} ${name} PARENT_SCOPE)
endfunction()

function(gouge_install_headers)
  foreach(folder ${ARGN})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gouge/${folder}
            FILES_MATCHING PATTERN "*.hpp" PATTERN "CMakeFiles" EXCLUDE)
  endforeach()
endfunction()

# The HDF5 layer every component writes through, and the empty warnings target that the
# static libraries name privately.
set_target_properties(gouge_hdf5 PROPERTIES EXPORT_NAME hdf5)
set_target_properties(gouge_warnings PROPERTIES EXPORT_NAME internal_warnings)
gouge_install_component(io gouge_hdf5 gouge_warnings)
gouge_install_headers(io)
install(FILES ${GOUGE_GENERATED_INCLUDE_DIR}/io/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gouge/io)

if(TARGET gouge_dem)
  set_target_properties(gouge_dem PROPERTIES EXPORT_NAME dem_engine)
  set_target_properties(gouge_dem_io PROPERTIES EXPORT_NAME dem_io)
  gouge_component_target(dem gouge_dem gouge_dem_io)
  gouge_install_component(dem gouge_stats gouge_dem gouge_dem_io gouge_component_dem)
  gouge_install_headers(dem stats)
endif()
if(TARGET gouge_homogenization)
  set_target_properties(gouge_homogenization PROPERTIES EXPORT_NAME homogenization)
  gouge_install_component(homogenization gouge_homogenization)
  gouge_install_headers(homogenization)
endif()
if(TARGET gouge_continuum_core)
  set_target_properties(gouge_continuum_core PROPERTIES EXPORT_NAME continuum_core)
  gouge_install_component(continuum_core gouge_continuum_core)
  gouge_install_headers(continuum)
endif()
if(TARGET gouge_continuum)
  set_target_properties(gouge_continuum PROPERTIES EXPORT_NAME continuum)
  gouge_install_component(continuum gouge_continuum)
endif()
if(TARGET gouge_calibration)
  set_target_properties(gouge_coupling PROPERTIES EXPORT_NAME comparison)
  set_target_properties(gouge_calibration PROPERTIES EXPORT_NAME calibration)
  gouge_component_target(coupling gouge_coupling gouge_calibration)
  gouge_install_component(coupling gouge_coupling gouge_calibration gouge_component_coupling)
  gouge_install_headers(coupling)
endif()
if(TARGET gouge)
  install(TARGETS gouge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/gouge)
# The Python reader (pure Python): PYTHONPATH=<prefix>/share/gouge/python.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/gouge DESTINATION ${CMAKE_INSTALL_DATADIR}/gouge/python
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

# GougeConfig.cmake.in reads GOUGE_WITH_VTK: what the installed components were built with.
configure_package_config_file(cmake/GougeConfig.cmake.in ${PROJECT_BINARY_DIR}/GougeConfig.cmake
                              INSTALL_DESTINATION ${GOUGE_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/GougeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/GougeConfig.cmake ${PROJECT_BINARY_DIR}/GougeConfigVersion.cmake
        DESTINATION ${GOUGE_CMAKE_DIR})
