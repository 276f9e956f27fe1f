# Benchmarks (see docs/BENCHMARKS.md; bench/run_benchmarks.sh builds Release and runs them all).
#   bench_vs_cgal      gdmr's serial reference vs CGAL's Delaunay_mesher_2 on one input and bound
#   bench_paper_table  the paper's Tables 1 and 2 (six domains, concentric shells off/on, any backend)
#   bench_host_arrays  the GPU fetch's host-side first step (sizing the mesh arrays), old against new
#   bench_vk_memory    Vulkan device memory alone: buffer creation / freeing per size, passes below / above 4 GiB
add_library(gdmr_bench_cgal STATIC cgal_mesher.cpp)
target_link_libraries(gdmr_bench_cgal PUBLIC gdmr_engine CGAL::CGAL)
target_include_directories(gdmr_bench_cgal PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_vs_cgal bench_vs_cgal.cpp)
target_link_libraries(bench_vs_cgal PRIVATE gdmr_bench_cgal)

add_executable(bench_paper_table bench_paper_table.cpp)
# gdmr_api: make_backend (a GPU backend without a device is skipped); the GPU libraries for the device names.
target_link_libraries(bench_paper_table PRIVATE gdmr_engine gdmr_api)
if(TARGET gdmr_vulkan)
  target_link_libraries(bench_paper_table PRIVATE gdmr_vulkan)
  target_compile_definitions(bench_paper_table PRIVATE GDMR_HAVE_VULKAN=1)
endif()
if(TARGET gdmr_cuda)
  target_link_libraries(bench_paper_table PRIVATE gdmr_cuda)
  target_compile_definitions(bench_paper_table PRIVATE GDMR_HAVE_CUDA=1)
endif()
target_include_directories(bench_paper_table PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bench_paper_table PRIVATE GDMR_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
if(GDMR_BUILD_TESTS)
  # Two domains through bench_paper_table and bench/paper_tables.py (a few seconds; longer on lavapipe).
  add_test(NAME paper_table COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_paper_table.sh
    $<TARGET_FILE:bench_paper_table> ${PROJECT_SOURCE_DIR})
  set_tests_properties(paper_table PROPERTIES TIMEOUT 120)
endif()

# bench_host_arrays: the fetch's host-side first step (sizing the mesh arrays), old and new (issue 17).
add_executable(bench_host_arrays bench_host_arrays.cpp)
target_link_libraries(bench_host_arrays PRIVATE gdmr_engine)

# bench_vk_memory: Vulkan allocation cost and memory access through big buffers (issue 17).
if(TARGET gdmr_vulkan)
  add_executable(bench_vk_memory bench_vk_memory.cpp)
  target_link_libraries(bench_vk_memory PRIVATE gdmr_vulkan)
endif()

# bench_backends: cpu / vulkan / cuda / CGAL side by side on one input (the GPU backends when they are built).
add_executable(bench_backends bench_backends.cpp)
target_link_libraries(bench_backends PRIVATE gdmr_bench_cgal)
if(TARGET gdmr_vulkan)
  target_link_libraries(bench_backends PRIVATE gdmr_vulkan)
  target_compile_definitions(bench_backends PRIVATE GDMR_HAVE_VULKAN=1)
endif()
if(TARGET gdmr_cuda)
  target_link_libraries(bench_backends PRIVATE gdmr_cuda)
  target_compile_definitions(bench_backends PRIVATE GDMR_HAVE_CUDA=1)
endif()

# bench_backend_auto: the time `--backend auto` takes to decide (no GPU: no driver probing) and a small run with it.
add_executable(bench_backend_auto bench_backend_auto.cpp)
target_link_libraries(bench_backend_auto PRIVATE gdmr_api)
target_compile_definitions(bench_backend_auto PRIVATE GDMR_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
