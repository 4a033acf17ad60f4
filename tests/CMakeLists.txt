find_package(GTest REQUIRED)
file(GLOB_RECURSE CONETRACE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(conetrace_tests ${CONETRACE_TEST_SOURCES})
target_link_libraries(conetrace_tests PRIVATE conetrace_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(conetrace_tests PRIVATE
  CONETRACE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  CONETRACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CONETRACE_BINARY="$<TARGET_FILE:conetrace>")
add_dependencies(conetrace_tests conetrace)
include(GoogleTest)
gtest_discover_tests(conetrace_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The installed tree, run from another folder (needs the man page target: help2man).
if(HELP2MAN)
  add_test(NAME Install.InstalledBinaryRunsFromAnotherFolder
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(Install.InstalledBinaryRunsFromAnotherFolder PROPERTIES TIMEOUT 300)
endif()

# MPI rendering, bit-identical to one process (needs an MPI build and mpirun).
find_program(MPIRUN mpirun)
if(MPI_C_FOUND AND MPIRUN)
  foreach(np 2 3)
    add_test(NAME Mpi.BitIdenticalToOneProcess.np${np}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:conetrace> ${PROJECT_SOURCE_DIR}/scenes ${np})
    set_tests_properties(Mpi.BitIdenticalToOneProcess.np${np} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
