# macro: deal.II quasi-static boundary-value problem (p4est, PETSc, MPI).
file(GLOB_RECURSE MACRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(macro STATIC ${MACRO_SOURCES})
target_include_directories(macro PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                        $<INSTALL_INTERFACE:${UNSAT_INSTALL_INCLUDEDIR}>)
unsat_use_dealii(macro)
unsat_warnings(macro)
