// An allocator whose resize() leaves new elements of plain types (ints, Vec2) uninitialised, for the mesh
// arrays: the GPU fetch sizes 5-20 GB of host arrays that its download then overwrites in full, and
// std::vector's zero fill of them was a whole extra pass over that memory (H100 run 10, docs/BENCHMARKS.md).
// Code that wants zeros says so: resize(n, T{}) (Mesh::resize_triangles and resize_vertices do).
#pragma once
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace gdmr {

template <class T>
struct NoInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  NoInitAllocator() = default;
  template <class U>
  NoInitAllocator(const NoInitAllocator<U>&) noexcept {}

  // Value-less construction: nothing for implicit-lifetime types (the allocation already holds their objects,
  // C++20 [intro.object]), default-initialisation otherwise.
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    if constexpr (!(std::is_trivially_copyable_v<U> && std::is_trivially_destructible_v<U>)) ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
template <class T, class U>
bool operator==(const NoInitAllocator<T>&, const NoInitAllocator<U>&) noexcept { return true; }

// One mesh array (see core/mesh.h).
template <class T>
using MeshArray = std::vector<T, NoInitAllocator<T>>;

}  // namespace gdmr
