# Benchmarks: never run by ctest, never pass/fail on time. Each benchmarks/*.cc
# becomes an executable in build/bin/ (e.g. dem_bench); files named
# micro_*.cc link micro only, the others link coupling (deal.II, MPI, HDF5).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${BENCH_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "^micro_" "" exe ${stem})
  add_executable(${exe} ${src})
  unsat_warnings(${exe})
  if(stem MATCHES "^micro_")
    target_link_libraries(${exe} PRIVATE micro benchmark::benchmark unsat_version)
  else()
    target_link_libraries(${exe} PRIVATE coupling benchmark::benchmark unsat_version)
    unsat_use_dealii(${exe})
  endif()
endforeach()
