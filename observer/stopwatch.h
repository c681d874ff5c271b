// Wall-clock seconds for progress lines and time budgets (never for results: a certificate is a
// deterministic function of its inputs).
#ifndef WG2_OBSERVER_STOPWATCH_H_
#define WG2_OBSERVER_STOPWATCH_H_

#include <chrono>

namespace wg2 {

// Seconds of the steady clock since `start`.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace wg2

#endif  // WG2_OBSERVER_STOPWATCH_H_
