#include "backends/cuda/cuda_predicate_eval.h"

#include <memory>

#include "backends/cuda/cuda_check.h"
#include "backends/cuda/cuda_predicates.cuh"

namespace gdmr {
namespace {

__device__ double2 d2(Vec2 v) { return make_double2(v.x, v.y); }

__global__ void predicates_kernel(const PredicateQuery* q, int* out, unsigned n) {
  const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const PredicateQuery& x = q[i];
  out[i] = x.incircle ? cuda::incircle(d2(x.a), d2(x.b), d2(x.c), d2(x.d)) : cuda::orient2d(d2(x.a), d2(x.b), d2(x.c));
}

struct DeviceFree {
  void operator()(void* p) const { (void)cudaFree(p); }
};
template <class T>
std::unique_ptr<T, DeviceFree> device_array(size_t n) {
  void* p = nullptr;
  GDMR_CUDA_CHECK(cudaMalloc(&p, n * sizeof(T)));
  return std::unique_ptr<T, DeviceFree>(static_cast<T*>(p));
}

}  // namespace

std::vector<int> evaluate_predicates_on_device(const std::vector<PredicateQuery>& queries) {
  std::vector<int> signs(queries.size());
  if (queries.empty()) return signs;
  const unsigned n = static_cast<unsigned>(queries.size());
  auto q = device_array<PredicateQuery>(n);
  auto out = device_array<int>(n);
  GDMR_CUDA_CHECK(cudaMemcpy(q.get(), queries.data(), n * sizeof(PredicateQuery), cudaMemcpyHostToDevice));
  predicates_kernel<<<(n + 127) / 128, 128>>>(q.get(), out.get(), n);
  GDMR_CUDA_CHECK(cudaGetLastError());
  GDMR_CUDA_CHECK(cudaMemcpy(signs.data(), out.get(), n * sizeof(int), cudaMemcpyDeviceToHost));
  return signs;
}

}  // namespace gdmr
