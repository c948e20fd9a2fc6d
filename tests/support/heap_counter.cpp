// The C allocator replacement behind heap_counter.h (glibc: the __libc_* functions are glibc's
// malloc itself, exported for exactly this use). Inside malloc nothing may allocate: the call
// stack comes from backtrace() (primed once at start-up, when it loads libgcc_s) and each frame's
// object from _dl_find_object (lock-free, no allocation).
#include "support/heap_counter.h"

#include <dlfcn.h>
#include <errno.h>
#include <execinfo.h>
#include <link.h>
#include <stdint.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" {
void* __libc_malloc(size_t);
void __libc_free(void*);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void* __libc_valloc(size_t);
void* __libc_pvalloc(size_t);
}

namespace {

constexpr int kMaxSites = 8, kMaxFrames = 16, kMaxObjects = 16;
struct Site {
    size_t bytes;
    int depth;
    void* frames[kMaxFrames];
};
struct Owner {
    const link_map* object;
    long count;
};

// Trivially constructed thread_locals of the executable: static TLS, no allocation to reach them.
thread_local bool t_counting = false;
thread_local bool t_in_hook = false;  // never count the hook's own work
thread_local long t_count = 0;
thread_local int t_sites = 0, t_owners = 0;
thread_local Site t_site[kMaxSites];
thread_local Owner t_owner[kMaxObjects];
thread_local const char* t_no_sites_of = nullptr;

const link_map* object_of(void* pc) {
    dl_find_object found;
    return _dl_find_object(pc, &found) == 0 ? found.dlfo_link_map : nullptr;
}

const char* base_name(const link_map* m) {
    if (!m || !m->l_name) return "?";
    const char* slash = std::strrchr(m->l_name, '/');
    return slash ? slash + 1 : m->l_name;
}

// The C and C++ runtimes: their frames are how an object allocates, not who.
bool runtime_library(const link_map* m) {
    const char* n = base_name(m);
    for (const char* lib : {"libc.so", "libstdc++.so", "libgcc_s.so", "libm.so"})
        if (std::strncmp(n, lib, std::strlen(lib)) == 0) return true;
    return false;
}

// Inlined into each replacement, so frame 0 of the stack is the replacement and frame 1 its caller.
__attribute__((always_inline)) inline void note(size_t bytes) {
    if (!t_counting || t_in_hook) return;
    t_in_hook = true;
    ++t_count;
    Site s;
    s.bytes = bytes;
    s.depth = backtrace(s.frames, kMaxFrames);
    const link_map* owner = nullptr;
    for (int k = 1; k < s.depth && !owner; ++k) {
        const link_map* m = object_of(s.frames[k]);
        if (m && !runtime_library(m)) owner = m;
    }
    int i = 0;
    while (i < t_owners && t_owner[i].object != owner) ++i;
    if (i == t_owners && t_owners < kMaxObjects) t_owner[t_owners++] = {owner, 0};
    if (i < t_owners) ++t_owner[i].count;
    if (t_sites < kMaxSites && !(t_no_sites_of && owner && std::strstr(base_name(owner), t_no_sites_of)))
        t_site[t_sites++] = s;
    t_in_hook = false;
}

// backtrace() loads libgcc_s on first use, which allocates: do that before any region.
struct Prime {
    Prime() {
        void* f[2];
        backtrace(f, 2);
    }
} g_prime;

}  // namespace

// Under AddressSanitizer or ThreadSanitizer the sanitizer is the process's allocator: replacing
// malloc as well crashes at start-up, so the replacement is left out and nothing is counted
// (heap_counter::sanitized(); the allocation tests skip).
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
extern "C" {
void* malloc(size_t n) {
    note(n);
    return __libc_malloc(n);
}
void free(void* p) { __libc_free(p); }
void* calloc(size_t n, size_t size) {
    note(n * size);
    return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
    note(n);
    return __libc_realloc(p, n);
}
void* reallocarray(void* p, size_t n, size_t size) {
    if (size && n > SIZE_MAX / size) {
        errno = ENOMEM;
        return nullptr;
    }
    note(n * size);
    return __libc_realloc(p, n * size);
}
void* memalign(size_t align, size_t n) {
    note(n);
    return __libc_memalign(align, n);
}
void* aligned_alloc(size_t align, size_t n) {
    note(n);
    return __libc_memalign(align, n);
}
int posix_memalign(void** out, size_t align, size_t n) {
    if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
    note(n);
    void* p = __libc_memalign(align, n);
    if (!p) return ENOMEM;
    *out = p;
    return 0;
}
void* valloc(size_t n) {
    note(n);
    return __libc_valloc(n);
}
void* pvalloc(size_t n) {
    note(n);
    return __libc_pvalloc(n);
}
}
#endif

namespace heap_counter {

Region::Region(const char* no_sites_of) : start_(t_count) {
    t_no_sites_of = no_sites_of;
    t_sites = 0;
    t_owners = 0;
    t_counting = true;
}

void Region::stop() {
    if (end_ >= 0) return;
    t_counting = false;
    end_ = t_count;
}

long Region::allocations() const { return (end_ >= 0 ? end_ : t_count) - start_; }

std::vector<ObjectCount> Region::by_object() const {
    std::vector<ObjectCount> out;
    for (int i = 0; i < t_owners; ++i)
        out.push_back({!t_owner[i].object                                        ? "?"
                       : t_owner[i].object->l_name && t_owner[i].object->l_name[0] ? base_name(t_owner[i].object)
                                                                                   : program_invocation_short_name,
                       t_owner[i].count});
    return out;
}

std::string Region::sites() const {
    std::string text;
    char line[512];
    for (int i = 0; i < t_sites; ++i) {
        const Site& s = t_site[i];
        std::snprintf(line, sizeof line, "allocation of %zu bytes:\n", s.bytes);
        text += line;
        for (int k = 1; k < s.depth; ++k) {
            Dl_info info{};
            if (dladdr(s.frames[k], &info) && info.dli_fname) {
                const char* slash = std::strrchr(info.dli_fname, '/');
                const char* base = static_cast<const char*>(info.dli_saddr ? info.dli_saddr : info.dli_fbase);
                std::snprintf(line, sizeof line, "    #%d %s(%s+0x%lx)\n", k, slash ? slash + 1 : info.dli_fname,
                              info.dli_sname ? info.dli_sname : "?",
                              static_cast<unsigned long>(static_cast<const char*>(s.frames[k]) - base));
            } else {
                std::snprintf(line, sizeof line, "    #%d %p\n", k, s.frames[k]);
            }
            text += line;
        }
    }
    return text;
}

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    return true;
#else
    return false;
#endif
}

bool installed() {
    // In a sanitizer build the replacement is not compiled in: "malloc" is then the sanitizer's,
    // which the comparison below would take for this one.
    if (sanitized()) return false;
    // What the dynamic linker binds "malloc" to for every object, compared with this definition.
    return reinterpret_cast<void*>(dlsym(RTLD_DEFAULT, "malloc")) == reinterpret_cast<void*>(&malloc);
}

}  // namespace heap_counter
