// The replaced allocation functions behind AllocationCounter (allocation_counter.h).
#include "tests/testing/allocation_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

// Counting is off except inside an AllocationCounter's lifetime.
std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0};     // operator new, any form
std::atomic<long> g_malloc_calls{0};  // blocks from the C allocator (malloc family)

void CountNew() {
  if (g_counting.load(std::memory_order_relaxed))
    g_new_calls.fetch_add(1, std::memory_order_relaxed);
}
void CountMalloc() {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  }
}

void* AllocateForNew(std::size_t size, std::size_t alignment) {
  CountNew();
  if (size == 0) size = 1;  // operator new returns a unique non-null pointer even for size 0
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else if (posix_memalign(&p, alignment, size) != 0) {
    p = nullptr;
  }
  return p;
}

void* AllocateForNewOrThrow(std::size_t size, std::size_t alignment) {
  void* p = AllocateForNew(size, alignment);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

// Every delete ends here. Not inlined: inlined into a delete-expression, a free() of a pointer from
// operator new draws g++'s -Wmismatched-new-delete, which does not know that this operator new
// allocates with malloc.
[[gnu::noinline]] void FreeBlock(void* p) noexcept { std::free(p); }

}  // namespace

// AddressSanitizer, as g++ (__SANITIZE_ADDRESS__) and clang (__has_feature) announce it.
#if defined(__SANITIZE_ADDRESS__)
#define WG2_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WG2_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(WG2_ADDRESS_SANITIZER)
// The sanitizer runtime calls the hook for every block its allocator hands out (malloc, calloc,
// realloc, the aligned forms, and hence our operator new). Declared here: g++ ships no
// <sanitizer/allocator_interface.h>; both compilers' runtimes export the function.
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void* ptr, std::size_t size),
    void (*free_hook)(const volatile void* ptr));
namespace {
void OnSanitizerMalloc(const volatile void*, std::size_t) { CountMalloc(); }
void OnSanitizerFree(const volatile void*) {}
const int g_sanitizer_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&OnSanitizerMalloc, &OnSanitizerFree);
}  // namespace
#else
// glibc's own implementations, which its free() pairs with (the same scheme as Drake's
// LimitMalloc). free() itself is not replaced: every block below is glibc's.
extern "C" void* __libc_malloc(std::size_t size) noexcept;
extern "C" void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
extern "C" void* __libc_realloc(void* p, std::size_t size) noexcept;
extern "C" void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;

extern "C" void* malloc(std::size_t size) noexcept {
  CountMalloc();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) noexcept {
  CountMalloc();
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) noexcept {
  CountMalloc();
  return __libc_realloc(p, size);
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  CountMalloc();
  return __libc_memalign(alignment, size);
}
extern "C" void* memalign(std::size_t alignment, std::size_t size) noexcept {
  CountMalloc();
  return __libc_memalign(alignment, size);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  // Its contract: a power of two that is a multiple of sizeof(void*), else EINVAL.
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  CountMalloc();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
#endif

// The replaceable global allocation functions ([new.delete]): all of them, so that no form of new
// escapes the count, and every delete frees what the matching new got from malloc/posix_memalign.
void* operator new(std::size_t size) { return AllocateForNewOrThrow(size, 0); }
void* operator new[](std::size_t size) { return AllocateForNewOrThrow(size, 0); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return AllocateForNew(size, 0);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return AllocateForNew(size, 0);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return AllocateForNewOrThrow(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return AllocateForNewOrThrow(size, static_cast<std::size_t>(alignment));
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return AllocateForNew(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  return AllocateForNew(size, static_cast<std::size_t>(alignment));
}
void operator delete(void* p) noexcept { FreeBlock(p); }
void operator delete[](void* p) noexcept { FreeBlock(p); }
void operator delete(void* p, std::size_t) noexcept { FreeBlock(p); }
void operator delete[](void* p, std::size_t) noexcept { FreeBlock(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { FreeBlock(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { FreeBlock(p); }
void operator delete(void* p, std::align_val_t) noexcept { FreeBlock(p); }
void operator delete[](void* p, std::align_val_t) noexcept { FreeBlock(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { FreeBlock(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { FreeBlock(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { FreeBlock(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { FreeBlock(p); }

namespace wg2::testing {

AllocationCounter::AllocationCounter() {
  g_new_calls.store(0);
  g_malloc_calls.store(0);
  g_counting.store(true);
}
AllocationCounter::~AllocationCounter() { g_counting.store(false); }
long AllocationCounter::new_calls() const { return g_new_calls.load(); }
long AllocationCounter::malloc_calls() const { return g_malloc_calls.load(); }

}  // namespace wg2::testing
