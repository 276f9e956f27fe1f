// Floating-point constructions and measures for the kernels: core/rules_math.h, the one source the serial
// reference and the GLSL passes compile too (here as __host__ __device__ functions in namespace gdmr, found from
// gdmr::cuda by ordinary lookup). Built with --fmad=false, so every rounding is the host's.
#pragma once
#include <cuda_runtime.h>

#include "core/rules_math.h"
