// The searches of design/ and verify/ bound boxes on several threads: body(worker, k) for every k in
// [0, count), worker w taking k = w, w + workers, ... (workers = min(threads, count); worker 0 is the
// calling thread). Results must depend on k alone (each worker owns its scratch, indexed by
// `worker`), so that they are the same for any thread count. The first exception a worker throws is
// rethrown here after every worker has stopped. Not real-time: it starts threads.
#ifndef WG2_OBSERVER_PARALLEL_FOR_H_
#define WG2_OBSERVER_PARALLEL_FOR_H_

#include <algorithm>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace wg2 {

// A round of work shorter than this [s] runs on one thread: starting threads costs tens of
// microseconds (more under the sanitizers). Callers time their previous round; results do not
// depend on the choice.
inline constexpr double kMinParallelRoundSeconds = 5e-4;

// The most threads a search of design/ or verify/ takes (their --threads option's range is 1..this).
inline constexpr int kMaxThreads = 256;

// The default of the commands' --threads: the machine's cores (1 when the library cannot tell).
inline int DefaultThreads() {
  return std::max(1, std::min(static_cast<int>(std::thread::hardware_concurrency()), kMaxThreads));
}

// The number of workers ParallelFor uses for `count` items on `threads` threads.
inline int ParallelWorkers(int count, int threads) { return std::max(1, std::min(threads, count)); }

template <typename Body>
void ParallelFor(int count, int threads, const Body& body) {
  const int workers = ParallelWorkers(count, threads);
  std::vector<std::exception_ptr> errors(workers);
  auto work = [&](int worker) {
    try {
      for (int k = worker; k < count; k += workers) body(worker, k);
    } catch (...) {
      errors[worker] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  int started = 1;
  try {
    for (; started < workers; ++started) pool.emplace_back(work, started);
  } catch (const std::system_error&) {
    // No more threads (a system limit): the workers not started run here, in turn.
  }
  for (int w = started; w < workers; ++w) work(w);
  work(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace wg2

#endif  // WG2_OBSERVER_PARALLEL_FOR_H_
