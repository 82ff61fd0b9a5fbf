# coupling: the application layer (parameters, file I/O, the executables) and
# the joining of the scales. Rooms (docs/architecture.md): app, io, point,
# calibration (the cell tests and the Mohr-Coulomb calibration), rve, fe2;
# apps and python on top.
# (paths relative to this folder, so that the clone's own path cannot match)
file(GLOB_RECURSE COUPLING_SOURCES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS *.cc)
list(FILTER COUPLING_SOURCES EXCLUDE REGEX "^(apps|python)/")
add_library(coupling STATIC ${COUPLING_SOURCES})
target_include_directories(coupling PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                           $<INSTALL_INTERFACE:${UNSAT_INSTALL_INCLUDEDIR}>)
target_compile_definitions(coupling PRIVATE UNSAT_FE2_VERSION="${PROJECT_VERSION}")
target_link_libraries(coupling PUBLIC micro macro MPI::MPI_CXX PkgConfig::HDF5
                                      nlohmann_json::nlohmann_json)
unsat_use_dealii(coupling)
unsat_warnings(coupling)

foreach(app rve fe2)
  add_executable(${app} apps/${app}.cc)
  target_link_libraries(${app} PRIVATE coupling unsat_version)
  unsat_use_dealii(${app})
  unsat_warnings(${app})
endforeach()

# The Python module unsat_fe2 (pybind11; docs/python.md).
add_subdirectory(python)
