// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: an allocator whose addresses grow in allocation order, so CGAL algorithms that order
// their elements by address (Mean_curvature_flow_skeletonization keeps std::set<edge_descriptor>
// of Polyhedron_3 handles, i.e. pointers) do the same work whatever the heap looked like before:
// with malloc, a skeleton computed on a thread that had already done other work differed by
// ~1e-4 m from the same skeleton computed first, so results depended on the thread count.
// Include it before any CGAL header in a firewall .cpp and define CGAL_ALLOCATOR with it.
#pragma once

#include <cstddef>
#include <memory>
#include <new>

namespace topomorph::cgal_support {

/// A bump region of reserved address space; freed only as a whole. Allocations never reuse
/// memory, so its footprint is the total allocated during one computation.
class OrderedArena {
 public:
  /// Reserves `reserve_bytes` of address space (pages are committed as they are touched).
  /// \throw std::bad_alloc when the reservation fails
  explicit OrderedArena(std::size_t reserve_bytes);
  ~OrderedArena();
  OrderedArena(const OrderedArena&) = delete;
  OrderedArena& operator=(const OrderedArena&) = delete;

  /// \throw std::bad_alloc when the reservation is exhausted
  [[nodiscard]] void* allocate(std::size_t bytes, std::size_t alignment);
  [[nodiscard]] bool owns(const void* p) const noexcept {
    const char* c = static_cast<const char*>(p);
    return c >= base_ && c < base_ + capacity_;
  }
  [[nodiscard]] std::size_t bytes_used() const noexcept { return used_; }

  /// The arena of the computation running on this thread (nullptr outside one). A thread-local
  /// because CGAL default-constructs its allocators; ArenaScope sets and restores it.
  static OrderedArena*& current() noexcept;

 private:
  char* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t used_ = 0;
};

/// Makes `arena` the current arena of this thread for the scope's lifetime. Every object allocated
/// from it must be destroyed before the scope ends.
class ArenaScope {
 public:
  explicit ArenaScope(OrderedArena& arena) noexcept : previous_(OrderedArena::current()) { OrderedArena::current() = &arena; }
  ~ArenaScope() { OrderedArena::current() = previous_; }
  ArenaScope(const ArenaScope&) = delete;
  ArenaScope& operator=(const ArenaScope&) = delete;

 private:
  OrderedArena* previous_;
};

/// std::allocator outside an ArenaScope, the current OrderedArena inside one.
template <class T>
struct OrderedAllocator {
  using value_type = T;
  OrderedAllocator() noexcept = default;
  template <class U>
  OrderedAllocator(const OrderedAllocator<U>&) noexcept {}  // implicit: allocator rebinding

  [[nodiscard]] T* allocate(std::size_t n) {
    if (OrderedArena* arena = OrderedArena::current()) return static_cast<T*>(arena->allocate(n * sizeof(T), alignof(T)));
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const OrderedArena* arena = OrderedArena::current();
    if (arena != nullptr && arena->owns(p)) return;  // freed with the arena
    std::allocator<T>().deallocate(p, n);
  }
  template <class U>
  bool operator==(const OrderedAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace topomorph::cgal_support
