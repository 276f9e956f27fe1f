// The device predicates (cuda_predicates.cuh) on a batch of queries, for tests and diagnostics: the passes decide
// every topological question with them, and their exact stage runs too rarely in a mesh to be tested there.
#pragma once
#include <vector>

#include "../../core/pslg.h"

namespace gdmr {

struct PredicateQuery {
  Vec2 a, b, c, d;
  bool incircle = false;  // false: orient2d(a, b, c); true: incircle(a, b, c, d)
};

// Each query's sign as the device computes it. Throws CudaError (a std::runtime_error) without a usable device.
std::vector<int> evaluate_predicates_on_device(const std::vector<PredicateQuery>& queries);

}  // namespace gdmr
