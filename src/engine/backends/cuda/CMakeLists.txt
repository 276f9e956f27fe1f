# gdmr_cuda: the CUDA backend — the host class (plain C++, compiled by the host compiler against the CUDA runtime
# API), every pass kernel in one translation unit (cuda_passes.cu: nvcc is slow, and whole units need no device
# link) and the predicates on a batch of queries for the tests (cuda_predicate_eval.cu).
# Added by the top level only when a CUDA compiler was found (GDMR_WITH_CUDA); it builds without a GPU.
find_package(CUDAToolkit REQUIRED)

# The top level's warning flags are host-compiler flags nvcc does not take: keep them for C++ only here (before the
# target exists: it copies the directory's options when created), and hand nvcc's host pass a -Wall of its own.
get_directory_property(gdmr_dir_opts COMPILE_OPTIONS)
list(TRANSFORM gdmr_dir_opts PREPEND "$<$<COMPILE_LANGUAGE:C,CXX>:")
list(TRANSFORM gdmr_dir_opts APPEND ">")
set_property(DIRECTORY PROPERTY COMPILE_OPTIONS "${gdmr_dir_opts}")

add_library(gdmr_cuda STATIC
  cuda_backend.cpp
  cuda_buffer.cpp
  cuda_profiler.cpp
  cuda_passes.cu
  cuda_predicate_eval.cu)
target_link_libraries(gdmr_cuda PUBLIC gdmr_engine CUDA::cudart_static)
# The static runtime: a test binary or the CLI then needs only the driver (libcuda) on the GPU machine.
set_target_properties(gdmr_cuda PROPERTIES CUDA_RUNTIME_LIBRARY Static)
target_compile_features(gdmr_cuda PUBLIC cxx_std_20)
# The kernels need C++17 only (CMake 3.25 knows no C++20 flag for nvcc 13).
set_property(TARGET gdmr_cuda PROPERTY CUDA_STANDARD 17)

target_compile_options(gdmr_cuda PRIVATE
  # --fmad=false: no fused multiply-add contraction. The predicates' double filter carries the host's error bounds,
  # which hold for plainly rounded products and sums only, and the constructed points (circumcentres, split points)
  # must round exactly as on the host so that every backend inserts bit-identical coordinates. Explicit fma() calls
  # (the exact stage's two_product) stay fused.
  $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>
  $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall>
  # Device-side diagnostics worth failing on: a host function called from device code.
  $<$<COMPILE_LANGUAGE:CUDA>:--Werror=cross-execution-space-call>)
