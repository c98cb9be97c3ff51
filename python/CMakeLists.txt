# python/: the Python module `sslrl` (docs/python.md), the front door above app. The compiled
# part is sslrl._core (pybind11); the pure-Python part (spaces, the gymnasium adapter,
# evaluation) is copied next to it, so that build/<preset>/python is an importable tree:
#   PYTHONPATH=build/release/python python3 -c "import sslrl"
set(SSLRL_PY_DIR ${CMAKE_BINARY_DIR}/python/sslrl)

Python3_add_library(sslrl_python MODULE WITH_SOABI
  src/module.cpp
  src/env.cpp
  src/sim_bindings.cpp)
target_link_libraries(sslrl_python PRIVATE pybind11::headers Python3::NumPy sslrl::app sslrl::tasks sslrl::options)
target_include_directories(sslrl_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(sslrl_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${SSLRL_PY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

file(GLOB SSLRL_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sslrl/*.py)
set(SSLRL_PY_COPIES "")
foreach(file IN LISTS SSLRL_PY_SOURCES)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${SSLRL_PY_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${SSLRL_PY_DIR}/${name}
    DEPENDS ${file} COMMENT "python: ${name}")
  list(APPEND SSLRL_PY_COPIES ${SSLRL_PY_DIR}/${name})
endforeach()
add_custom_target(sslrl_python_files ALL DEPENDS ${SSLRL_PY_COPIES})
add_dependencies(sslrl_python sslrl_python_files)

install(TARGETS sslrl_python LIBRARY DESTINATION sslrl COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${SSLRL_PY_SOURCES} DESTINATION sslrl COMPONENT python EXCLUDE_FROM_ALL)

if(SSLRL_BUILD_TESTS)
  # The pytest suite (python/tests), run by ctest against the build tree's module.
  add_test(NAME python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SSLRL_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1"
    TIMEOUT 600 LABELS python COST 24)  # COST: its rough seconds (tests/app/slow_tests.cmake)
endif()
