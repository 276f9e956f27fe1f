#version 460
/* Device-side MIS, pass 1: every candidate claims each triangle of its footprint with its key (atomicMax), so each
 * triangle ends up held by the highest-precedence candidate that wants it. The claim buffer is cleared by the host
 * before this pass. Reference: refine/mis.cpp ClaimMis::select. */
#include "mesh.glsl"
#include "mis.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint i = gl_GlobalInvocationID.x;
  if (i >= pass_n()) return;
  GpuCandidate c = at_c(g_cands, i).v[0];
  uint64_t key = claim_key(c);
  for (uint k = 0u; k < c.fp_count; ++k) atomicMax(at_u64(g_mis_claim, at_u(g_footprint, c.fp_begin + k).v[0]).v[0], key);
}
