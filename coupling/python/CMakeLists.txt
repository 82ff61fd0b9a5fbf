# unsat_fe2: the Python module (pybind11) over micro/, coupling/point and
# coupling/rve (docs/python.md). It binds the C++ classes; nothing is
# re-implemented here. Built into build/python: PYTHONPATH=build/python.
# The interpreter is Debian's /usr/bin/python3 unless -DPython3_EXECUTABLE=...
# names another (a pyenv or conda python first on PATH would otherwise win).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.7 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

# NO_EXTRAS: no link-time optimisation across the static libraries (minutes
# of linking for nothing measured) and no strip step.
pybind11_add_module(unsat_fe2 MODULE NO_EXTRAS module.cc cells.cc point.cc
                     particles.cc)
target_link_libraries(unsat_fe2 PRIVATE coupling unsat_version)
unsat_use_dealii(unsat_fe2)
unsat_warnings(unsat_fe2)
# GCC 12 -O3 warns that pybind11's Eigen caster (pybind11/eigen/matrix.h) may
# read an uninitialised Matrix3d it has just constructed: a false positive in
# the library's header, not in this code.
target_compile_options(unsat_fe2 PRIVATE -Wno-maybe-uninitialized)
set_target_properties(unsat_fe2 PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                           ${PROJECT_BINARY_DIR}/python)

# cmake --install: the module goes where the interpreter it was built for looks for
# packages under a prefix: lib/python3.X/dist-packages on Debian (on sys.path
# for /usr and /usr/local), lib/python3.X/site-packages elsewhere.
if(NOT DEFINED UNSAT_INSTALL_PYTHONDIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print('dist' if 'dist-packages' in sysconfig.get_path('platlib') else 'site')"
    OUTPUT_VARIABLE _unsat_py_kind OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _unsat_py_kind STREQUAL "dist")
    set(_unsat_py_kind "site")
  endif()
  set(UNSAT_INSTALL_PYTHONDIR
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_unsat_py_kind}-packages"
      CACHE STRING "Where cmake --install puts the Python module (relative to the prefix)")
endif()
install(TARGETS unsat_fe2 LIBRARY DESTINATION ${UNSAT_INSTALL_PYTHONDIR})
