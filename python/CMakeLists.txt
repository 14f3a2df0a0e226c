# The `lucent` Python module: the pybind11 extension lucent._lucent beside python/lucent/*.py,
# assembled in <build>/python/lucent so the tests import it in place (PYTHONPATH=<build>/python),
# and installed into <prefix>/lib/python3/dist-packages/lucent (Debian's layout).
# Debian's own python3 (the one python3-numpy and python3-pytest are installed for) unless the
# caller names another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "python: Python 3 or pybind11 not found (apt-get install python3-dev pybind11-dev); "
                 "the lucent module is not built")
  return()
endif()

set(package_dir ${PROJECT_BINARY_DIR}/python/lucent)
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(lucent_python MODULE ${binding_sources})
set_target_properties(lucent_python PROPERTIES OUTPUT_NAME _lucent LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(lucent_python PRIVATE lucent::lucent lucent_warnings)

set(package_files __init__.py __init__.pyi py.typed batch.py)
foreach(file IN LISTS package_files)
  configure_file(lucent/${file} ${package_dir}/${file} COPYONLY)
endforeach()

set(LUCENT_PYTHON_DIR lib/python3/dist-packages/lucent)
install(TARGETS lucent_python LIBRARY DESTINATION ${LUCENT_PYTHON_DIR})
list(TRANSFORM package_files PREPEND lucent/)
install(FILES ${package_files} DESTINATION ${LUCENT_PYTHON_DIR})

if(LUCENT_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LUCENT_CLI=$<TARGET_FILE:lucent>;LUCENT_DEFAULT_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")
endif()
