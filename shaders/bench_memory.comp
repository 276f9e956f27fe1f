/* Harness for bench/bench_vk_memory.cpp: one pass over `count` uints of a buffer, to time memory access through
 * a buffer reference below and above 4 GiB (issue 17: the refinement passes ran 10-30x slower on NVIDIA once a
 * mesh buffer passed 4 GiB, docs/BENCHMARKS.md).
 *   mode bit 0 clear (stream): dst[first + i] = src[first + i] + 1
 *   mode bit 0 set (gather):   dst[first + i] = src[first + hash(i) % count], as the mesh passes read neighbours
 *   mode bit 1 clear: the element's address computed in 64 bits; set: a 32-bit element index into the array, as
 *   the mesh passes index theirs (first + i must then stay below 2^32)
 *   mode bit 2 set (with bit 1): an atomicAdd on dst[first + j] instead of the store, as the claims passes do;
 *   bit 3 set too: a 64-bit atomicMax on the uint64 at that word pair (flip_mark's claims)
 *   mode bit 4 set (with bit 1): 56-byte records, laid out as the candidate pool's (shaders/mesh.glsl), copied
 *   from record j to record i, `count` records from record `first` (the pool passes 4 GiB first at 502M triangles)
 * `first` places the range anywhere in the buffer.
 */
#version 450
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require

layout(local_size_x = 256) in;

layout(buffer_reference, std430, buffer_reference_align = 4) buffer Words { uint w[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Longs { uint64_t l[]; };
struct Record {
  double px, py, priority;
  uint kind, loc, where_, source, segment, fp_begin, fp_count, new_triangles;
};
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Records { Record r[]; };

layout(push_constant) uniform Push {
  Words src;
  Words dst;
  uint64_t first;
  uint count;
  uint mode;
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  if (i >= pc.count) return;
  const uint j = (pc.mode & 1u) == 0u ? i : uint((uint64_t(i) * 2654435761ul) % uint64_t(pc.count));
  if ((pc.mode & 16u) != 0u) {
    const uint f = uint(pc.first);
    Record x = Records(pc.src).r[f + j];
    x.new_triangles += 1u;
    Records(pc.dst).r[f + i] = x;
  } else if ((pc.mode & 12u) == 12u) {
    const uint f = uint(pc.first) / 2u;
    atomicMax(Longs(pc.dst).l[f + j / 2u], uint64_t(i));
  } else if ((pc.mode & 4u) != 0u) {
    const uint f = uint(pc.first);
    atomicAdd(pc.dst.w[f + j], 1u);
  } else if ((pc.mode & 2u) != 0u) {
    const uint f = uint(pc.first);
    pc.dst.w[f + i] = pc.src.w[f + j] + 1u;
  } else {
    Words s = Words(uint64_t(pc.src) + 4ul * (pc.first + uint64_t(j)));
    Words d = Words(uint64_t(pc.dst) + 4ul * (pc.first + uint64_t(i)));
    d.w[0] = s.w[0] + 1u;
  }
}
