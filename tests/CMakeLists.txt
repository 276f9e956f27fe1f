find_package(GTest REQUIRED)
include(GoogleTest)
# One test binary; each test_*.cpp is one area. Test data paths come in through compile definitions.
file(GLOB GDMR_TEST_SOURCES CONFIGURE_DEPENDS test_*.cpp)
add_executable(gdmr_tests ${GDMR_TEST_SOURCES})
# CGAL directly: test_checker.cpp builds reference triangulations with it (the engine links it privately).
target_link_libraries(gdmr_tests PRIVATE gdmr_api gdmr_engine CGAL::CGAL GTest::gtest GTest::gtest_main)
target_compile_definitions(gdmr_tests PRIVATE
  GDMR_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  GDMR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GDMR_BENCH_DIR="${PROJECT_SOURCE_DIR}/bench"
  GDMR_CLI_PATH="$<TARGET_FILE:gdmr>")
add_dependencies(gdmr_tests gdmr)
if(TARGET gdmr_vulkan)
  target_link_libraries(gdmr_tests PRIVATE gdmr_vulkan)
  target_compile_definitions(gdmr_tests PRIVATE GDMR_HAVE_VULKAN=1)
endif()
if(TARGET gdmr_cuda)
  target_link_libraries(gdmr_tests PRIVATE gdmr_cuda)
  target_compile_definitions(gdmr_tests PRIVATE GDMR_HAVE_CUDA=1)
endif()
gtest_discover_tests(gdmr_tests DISCOVERY_TIMEOUT 60)

# cmake --install into a temporary prefix, then examples/ configured with find_package(gdmr), built and run.
add_test(NAME install_and_example
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/examples ${CMAKE_COMMAND})
set_tests_properties(install_and_example PROPERTIES TIMEOUT 180)

# VTK itself (vtkXMLUnstructuredGridReader) reads the compressed binary .vtu the gdmr program writes. Debian's
# python3-vtk9 is built for /usr/bin/python3, whatever python3 comes first on the PATH; without VTK the test
# reports itself skipped (exit 77).
if(EXISTS /usr/bin/python3)
  add_test(NAME vtk_reads_vtu COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_vtu.py $<TARGET_FILE:gdmr>)
  set_tests_properties(vtk_reads_vtu PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# The include rules between the source folders (docs/ARCHITECTURE.md, Layers): a grep, no build needed.
add_test(NAME layering COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh ${PROJECT_SOURCE_DIR})
# The installed headers find each other without an include directory of their own: every include in an engine
# header is relative to that header (scripts/check-header-includes.sh). A grep too.
add_test(NAME header_includes COMMAND sh ${PROJECT_SOURCE_DIR}/scripts/check-header-includes.sh ${PROJECT_SOURCE_DIR})
