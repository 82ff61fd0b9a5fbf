# Tests: every folder is a ctest label (unit, verification, regression, mpi,
# stability). A test is registered by dropping a file into a folder:
#   micro_*.cc     GoogleTest, links micro only (each TEST is a ctest test)
#   other *.cc     GoogleTest with MPI initialised, links coupling (so macro and
#                  deal.II too); in mpi/ it runs at 1 and at 2 ranks
#   *.sh           bash script, called as: script BIN_DIR SOURCE_DIR WORK_DIR
include(GoogleTest)

# OpenMPI refuses root unless told; CI runs as root.
set(UNSAT_MPI_ENV
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none"
)

add_library(unsat_test_main STATIC support/mpi_gtest_main.cc)
target_link_libraries(unsat_test_main PUBLIC GTest::gtest coupling)
unsat_use_dealii(unsat_test_main)
unsat_warnings(unsat_test_main)

function(unsat_add_test_folder folder)
  set(label ${folder})
  file(GLOB cc_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  foreach(src ${cc_tests})
    get_filename_component(stem ${src} NAME_WE)
    set(exe test_${folder}_${stem})
    add_executable(${exe} ${src})
    set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    unsat_warnings(${exe})
    if(stem MATCHES "^micro_" AND NOT folder STREQUAL "mpi")
      target_link_libraries(${exe} PRIVATE micro GTest::gtest_main)
      gtest_discover_tests(${exe}
        TEST_PREFIX "${folder}/${stem}/"
        PROPERTIES LABELS ${label} TIMEOUT 900
        DISCOVERY_TIMEOUT 60)
    else()
      target_link_libraries(${exe} PRIVATE unsat_test_main)
      unsat_use_dealii(${exe})
      if(folder STREQUAL "mpi")
        foreach(np 1 2)
          add_test(NAME ${folder}/${stem}/np${np}
            COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
                    $<TARGET_FILE:${exe}>)
          set_tests_properties(${folder}/${stem}/np${np} PROPERTIES
            LABELS "${label}" ENVIRONMENT "${UNSAT_MPI_ENV}" TIMEOUT 900
            PROCESSORS ${np})
        endforeach()
      else()
        add_test(NAME ${folder}/${stem} COMMAND ${exe})
        set_tests_properties(${folder}/${stem} PROPERTIES
          LABELS "${label}" ENVIRONMENT "${UNSAT_MPI_ENV}" TIMEOUT 900)
      endif()
    endif()
  endforeach()

  file(GLOB sh_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.sh)
  foreach(src ${sh_tests})
    get_filename_component(stem ${src} NAME_WE)
    set(work ${CMAKE_BINARY_DIR}/tests/work/${folder}_${stem})
    add_test(NAME ${folder}/${stem}
      COMMAND bash ${src} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} ${work})
    # a script that starts 2 ranks reserves 2 processors (ctest -j2 then
    # runs it alone instead of beside another test on the 2 cores)
    file(READ ${src} body)
    set(np 1)
    if(body MATCHES "mpiexec -n 2")
      set(np 2)
    endif()
    set_tests_properties(${folder}/${stem} PROPERTIES
      LABELS "${label}" ENVIRONMENT "${UNSAT_MPI_ENV}" TIMEOUT 900 PROCESSORS ${np})
  endforeach()
endfunction()

foreach(folder unit verification regression mpi stability)
  unsat_add_test_folder(${folder})
endforeach()

# a rank left alone in a collective hangs: these fail by ctest's timeout
# instead of holding the suite for 900 s
foreach(np 1 2)
  set_tests_properties(mpi/macro_one_rank_failure/np${np} PROPERTIES TIMEOUT 120
    LABELS "mpi;stability")
endforeach()
