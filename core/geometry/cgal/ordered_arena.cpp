// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/geometry/cgal/ordered_arena.h"

#include <sys/mman.h>

namespace topomorph::cgal_support {

OrderedArena::OrderedArena(std::size_t reserve_bytes) : capacity_(reserve_bytes) {
  // MAP_NORESERVE: the reservation costs address space only; memory is committed page by page.
  void* p = ::mmap(nullptr, capacity_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  base_ = static_cast<char*>(p);
}

OrderedArena::~OrderedArena() { ::munmap(base_, capacity_); }

void* OrderedArena::allocate(std::size_t bytes, std::size_t alignment) {
  const std::size_t start = (used_ + alignment - 1) / alignment * alignment;
  if (start > capacity_ || bytes > capacity_ - start) throw std::bad_alloc();
  used_ = start + bytes;
  return base_ + start;
}

OrderedArena*& OrderedArena::current() noexcept {
  thread_local OrderedArena* arena = nullptr;
  return arena;
}

}  // namespace topomorph::cgal_support
