cmake_minimum_required(VERSION 3.25)
project(gdmr VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the mesher is useless slow.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GDMR_BUILD_TESTS "Build the test suite" ON)
option(GDMR_BUILD_BENCH "Build the benchmarks (needs CGAL's mesher, always present with libcgal-dev)" ON)
option(GDMR_WITH_VULKAN "Build the Vulkan compute backend" ON)
option(GDMR_WITH_VIEWER "Build the GLFW + ImGui viewer" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

find_package(CGAL REQUIRED)

add_subdirectory(src/engine)
if(GDMR_WITH_VULKAN)
  add_subdirectory(src/engine/backends/vulkan)
endif()
add_subdirectory(src/cli)
if(GDMR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GDMR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
