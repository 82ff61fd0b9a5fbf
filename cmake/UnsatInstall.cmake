# cmake --install BUILD [--prefix DIR]: the programs, the headers, the static
# libraries, the Python module and a package configuration, so that a
# downstream CMake project finds the libraries with
#
#   find_package(unsat_fe2 0.1 REQUIRED)            # micro, macro, coupling
#   find_package(unsat_fe2 0.1 REQUIRED COMPONENTS micro)   # Eigen only
#   target_link_libraries(my_app PRIVATE unsat_fe2::micro)
#
# (docs/install.md; tests/regression/install_consumer.sh builds a consumer).
include(CMakePackageConfigHelpers)

set(UNSAT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/unsat_fe2)

# --- programs -------------------------------------------------------------
# rve, fe2 and the benchmark programs of benchmarks/ (every executable in bin/)
set(_unsat_programs rve fe2)
get_property(_unsat_bench_targets DIRECTORY ${PROJECT_SOURCE_DIR}/benchmarks
             PROPERTY BUILDSYSTEM_TARGETS)
list(APPEND _unsat_programs ${_unsat_bench_targets})
install(TARGETS ${_unsat_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# --- libraries and headers -----------------------------------------------
# Two export sets: micro (needs Eigen only) and the rest (deal.II, MPI, HDF5),
# so that a consumer of the DEM cell alone does not have to find deal.II.
set_target_properties(unsat_version PROPERTIES EXPORT_NAME version)
install(TARGETS micro unsat_version EXPORT unsat_fe2MicroTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS macro coupling EXPORT unsat_fe2Targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT unsat_fe2MicroTargets NAMESPACE unsat_fe2::
        DESTINATION ${UNSAT_INSTALL_CMAKEDIR})
install(EXPORT unsat_fe2Targets NAMESPACE unsat_fe2::
        DESTINATION ${UNSAT_INSTALL_CMAKEDIR})

# every header of the three libraries, in the layout of the source tree
install(DIRECTORY ${PROJECT_SOURCE_DIR}/micro ${PROJECT_SOURCE_DIR}/macro
        DESTINATION ${UNSAT_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/coupling
        DESTINATION ${UNSAT_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h"
        PATTERN "apps" EXCLUDE PATTERN "python" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/generated/unsat_fe2_version.h
        DESTINATION ${UNSAT_INSTALL_INCLUDEDIR})

# --- the plot scripts (the Python module: coupling/python/CMakeLists.txt) -
install(PROGRAMS ${PROJECT_SOURCE_DIR}/examples/plot/plot_rve.py
                 ${PROJECT_SOURCE_DIR}/examples/plot/plot_fe2.py
                 ${PROJECT_SOURCE_DIR}/examples/plot/plot_fields.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/unsat_fe2/plot)

# --- package configuration -----------------------------------------------
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/unsat_fe2Config.cmake.in
  ${PROJECT_BINARY_DIR}/unsat_fe2Config.cmake
  INSTALL_DESTINATION ${UNSAT_INSTALL_CMAKEDIR})
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/unsat_fe2ConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  # 0.x: a new minor version may change any interface
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/unsat_fe2Config.cmake
              ${PROJECT_BINARY_DIR}/unsat_fe2ConfigVersion.cmake
        DESTINATION ${UNSAT_INSTALL_CMAKEDIR})
