# A downstream project of an installed unsat-fe2 (tests/regression/install_consumer.sh):
# find_package(unsat_fe2) and one program on its DEM library.
cmake_minimum_required(VERSION 3.18)
project(unsat_fe2_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
# CONSUMER_VERSION, CONSUMER_COMPONENTS: what the test asks for (default: 0.1,
# every component, so that the whole configuration resolves)
set(CONSUMER_VERSION 0.1 CACHE STRING "")
set(CONSUMER_COMPONENTS "" CACHE STRING "")
if(CONSUMER_COMPONENTS)
  find_package(unsat_fe2 ${CONSUMER_VERSION} REQUIRED COMPONENTS ${CONSUMER_COMPONENTS})
else()
  find_package(unsat_fe2 ${CONSUMER_VERSION} REQUIRED)
endif()
message(STATUS "unsat_fe2 ${unsat_fe2_VERSION} (git ${unsat_fe2_GIT_DESCRIBE}), Python module in ${unsat_fe2_PYTHONDIR}")
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE unsat_fe2::micro unsat_fe2::version)
