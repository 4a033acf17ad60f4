# The Python module `conetrace` (pybind11): a package of conetrace/__init__.py (scene dicts and paths,
# overrides, SceneError with its JSON path) over the compiled _conetrace (parse, render, compare, read images).
# The build tree's python/ folder is importable as is (PYTHONPATH=build/release/python).
pybind11_add_module(_conetrace MODULE module.cpp)
target_link_libraries(_conetrace PRIVATE conetrace_lib)
set_target_properties(_conetrace PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/conetrace)
configure_file(conetrace/__init__.py ${CMAKE_CURRENT_BINARY_DIR}/conetrace/__init__.py COPYONLY)

set(CONETRACE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the conetrace Python package, relative to the prefix")
install(TARGETS _conetrace LIBRARY DESTINATION ${CONETRACE_PYTHON_INSTALL_DIR}/conetrace)
install(FILES conetrace/__init__.py DESTINATION ${CONETRACE_PYTHON_INSTALL_DIR}/conetrace)

# Every pytest function is its own ctest entry (Python.<name>), so the suite's count includes them.
if(CONETRACE_BUILD_TESTS)
  set(test_file ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_conetrace.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${test_file})
  file(STRINGS ${test_file} test_lines REGEX "^def test_")
  foreach(line IN LISTS test_lines)
    string(REGEX REPLACE "^def (test_[A-Za-z0-9_]+).*" "\\1" name "${line}")
    add_test(NAME Python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${test_file}::${name}")
    set_tests_properties(Python.${name} PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};CONETRACE_BINARY=$<TARGET_FILE:conetrace>;CONETRACE_SCENES=${PROJECT_SOURCE_DIR}/scenes")
  endforeach()
endif()
