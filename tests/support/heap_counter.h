// Counts heap allocations made by the calling thread inside a counting region, to check that
// per-frame paths do not allocate, and tells which shared object made each one. Link
// heap_counter.cpp into the test executable: it replaces the C allocator (malloc, calloc, realloc,
// reallocarray, the aligned variants, free), forwarding every call to glibc's own implementation.
// Every operator new variant (sized, aligned, nothrow, arrays) of every shared object ends up in
// these functions, so all allocations are seen and a block is always freed by the allocator that
// made it (replacing only some operator new variants in a loader test did not give that:
// munmap_chunk crashes).
#pragma once
#include <string>
#include <vector>

namespace heap_counter {

// Allocations of one object: the first frame of the allocation's call stack outside the C and
// C++ runtime libraries (so std::vector growth inlined into the layer counts as the layer's).
struct ObjectCount {
    std::string object;  // file name without directory; the test executable's own name for the test
    long allocations = 0;
};

// Counts the calling thread's allocations from construction until stop() or destruction; other
// threads are never counted. Regions do not nest.
class Region {
public:
    // `no_sites_of`: a part of an object's file name whose allocations are counted but not kept
    // as sites (so the sites show the allocations that matter).
    explicit Region(const char* no_sites_of = nullptr);
    ~Region() { stop(); }
    Region(const Region&) = delete;
    Region& operator=(const Region&) = delete;
    void stop();
    long allocations() const;
    // Per object, after stop() (it allocates).
    std::vector<ObjectCount> by_object() const;
    // The first allocations, one block each: size and call stack (object and symbol per frame).
    // After stop() (it allocates).
    std::string sites() const;

private:
    long start_;
    long end_ = -1;
};

// True when this replacement is the malloc the process uses (it was linked into the executable
// and the dynamic linker bound malloc to it).
bool installed();
// True in a sanitizer build (INTENTBODY_SANITIZE): the sanitizer replaces the C allocator itself,
// so this one is not compiled in and nothing is counted.
bool sanitized();

// First line of every test that counts allocations.
#define HEAP_COUNTER_SKIP_UNDER_SANITIZERS() \
    if (heap_counter::sanitized()) GTEST_SKIP() << "allocation counting is off in a sanitizer build (the sanitizer is the allocator)"


}  // namespace heap_counter
