# micro: the DEM cell. Eigen only: no deal.II, no MPI, no file formats.
file(GLOB_RECURSE MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(micro STATIC ${MICRO_SOURCES})
target_include_directories(micro PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                        $<INSTALL_INTERFACE:${UNSAT_INSTALL_INCLUDEDIR}>)
target_link_libraries(micro PUBLIC Eigen3::Eigen)
unsat_warnings(micro)
