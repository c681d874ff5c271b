// Counts heap allocations while an AllocationCounter is alive: the allocation guard of the real-time
// tests (STYLE.md; Drake's LimitMalloc). Linking the object library wg2_allocation_counter into a
// test binary (tests/CMakeLists.txt) replaces, for that binary,
//  - the global operator new, all of its replaceable forms, by counting versions over
//    malloc/posix_memalign (the matching deletes free);
//  - the C allocator itself, because Eigen's dynamic-size storage calls std::malloc directly and
//    never goes through operator new (AllocationCounter.SeesEigenHeapStorage shows it). In a plain
//    build the malloc family is interposed over glibc's __libc_* entry points; under
//    AddressSanitizer (which owns the C allocator, and whose free would refuse blocks it did not
//    hand out) allocations are counted through the sanitizer's own allocation hook,
//    __sanitizer_install_malloc_and_free_hooks, instead. Either way the sanitizer keeps checking
//    every block: operator new's blocks come from its malloc.
//
//   {
//     wg2::testing::AllocationCounter counter;
//     ndo.Step(...);
//     EXPECT_EQ(counter.new_calls() + counter.malloc_calls(), 0);
//   }
#ifndef WG2_TESTS_TESTING_ALLOCATION_COUNTER_H_
#define WG2_TESTS_TESTING_ALLOCATION_COUNTER_H_

namespace wg2::testing {

// Arms both counters for its lifetime (one at a time; the tests are single-threaded, the counters
// atomic so that a stray allocation on another thread is at least counted safely).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  long new_calls() const;     // operator new, any form
  long malloc_calls() const;  // blocks from the C allocator (malloc family)
};

}  // namespace wg2::testing

#endif  // WG2_TESTS_TESTING_ALLOCATION_COUNTER_H_
