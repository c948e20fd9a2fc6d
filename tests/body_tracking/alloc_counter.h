// Counts heap allocations made by the calling thread, to check that per-frame paths do not allocate.
// Include in exactly one translation unit of a test executable: it replaces global operator new.
#pragma once
#include <cstddef>
#include <cstdlib>
#include <new>

namespace alloc_counter {
inline thread_local long g_count = 0;
inline long count() { return g_count; }
}  // namespace alloc_counter

void* operator new(std::size_t n) {
    ++alloc_counter::g_count;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    ++alloc_counter::g_count;
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
