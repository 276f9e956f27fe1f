# The Python module `gdmr` (pybind11 over gdmr_api): gdmr.refine, gdmr.Mesher, gdmr.read_poly. Built when
# pybind11 and a Python with numpy are found; skipped with a message otherwise (GDMR_WITH_PYTHON=OFF skips it too).
if(GDMR_BUILD_FUZZERS)
  return()  # sanitizer-instrumented code cannot be loaded into a plain interpreter
endif()

# The module is only useful with numpy, and its tests need it: prefer the first python3 on the PATH that has
# numpy, else the system's (a pyenv or virtualenv interpreter ahead of Debian's often lacks python3-numpy).
# -DPython3_EXECUTABLE=... chooses outright.
if(NOT DEFINED Python3_EXECUTABLE)
  find_program(gdmr_python_on_path NAMES python3 NO_CACHE)
  foreach(candidate IN ITEMS "${gdmr_python_on_path}" /usr/bin/python3)
    if(candidate AND EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE has_numpy OUTPUT_QUIET ERROR_QUIET)
      if(has_numpy EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "The Python the gdmr module is built for (one with numpy)")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
find_package(pybind11 CONFIG QUIET)  # after Python3: pybind11 then uses the interpreter found above
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "gdmr: no Python module (needs pybind11 and Python 3 with numpy: apt-get install pybind11-dev "
                 "python3-dev python3-numpy)")
  return()
endif()
message(STATUS "gdmr: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

file(GLOB GDMR_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(gdmr_python MODULE ${GDMR_PYTHON_SOURCES})
# The import name is gdmr (the target name gdmr is the CLI's).
set_target_properties(gdmr_python PROPERTIES OUTPUT_NAME gdmr)
target_link_libraries(gdmr_python PRIVATE gdmr_api)
target_compile_definitions(gdmr_python PRIVATE GDMR_VERSION="${PROJECT_VERSION}")

# Debian's Python looks in dist-packages, not site-packages: under the default prefix /usr/local that is
# lib/python3.X/dist-packages, which is on its sys.path. Other Pythons keep site-packages.
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import sys; print(any(p.endswith('dist-packages') for p in sys.path))"
                OUTPUT_VARIABLE gdmr_python_debian OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(gdmr_python_debian STREQUAL "True")
  set(gdmr_python_packages dist-packages)
else()
  set(gdmr_python_packages site-packages)
endif()
set(GDMR_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${gdmr_python_packages}"
    CACHE STRING "Where cmake --install puts the gdmr Python module (relative to the prefix)")
install(TARGETS gdmr_python LIBRARY DESTINATION ${GDMR_PYTHON_INSTALL_DIR})

if(GDMR_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level's enable_testing() runs
  add_test(NAME python_bindings
    COMMAND ${Python3_EXECUTABLE} -m unittest -v test_python
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME python_triangulate
    COMMAND ${Python3_EXECUTABLE} -m unittest -v test_python_triangulate
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests)
  # pip install . into a fresh virtual environment, offline, reusing this build tree.
  add_test(NAME pip_install
    COMMAND ${PROJECT_SOURCE_DIR}/tests/test_pip_install.sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(pip_install PROPERTIES TIMEOUT 300)
  set_tests_properties(python_bindings python_triangulate PROPERTIES TIMEOUT 120
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=$<TARGET_FILE_DIR:gdmr_python>;GDMR_CLI=$<TARGET_FILE:gdmr>;GDMR_ASSETS_DIR=${PROJECT_SOURCE_DIR}/assets;GDMR_TEST_DATA_DIR=${PROJECT_SOURCE_DIR}/tests/data")
endif()
