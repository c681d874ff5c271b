// Rigorous interval scalar for the templated math (observer/dynamics.h, observer/chain.h): design/
// and verify/ evaluate the SAME dynamics as the run-time code, with Scalar = wg2::Interval, over
// boxes of states, and every entry of the result encloses the exact real value for every state in
// the box (and also the value the double code computes there: see "Why this is rigorous", 3).
//
// Usage (the target wg2_interval adds -frounding-math, see below):
//   #include "observer/dynamics.h"
//   #include "observer/math/interval.h"
//   const auto chain = wg2::MakeChain<wg2::Interval, 2>(model);
//   const wg2::VectorN<wg2::Interval, 2> q = wg2::MakeBox<2>(q_lo, q_hi);   // [rad]
//   const wg2::VectorN<wg2::Interval, 2> dq = wg2::MakeBox<2>(dq_lo, dq_hi);  // [rad/s]
//   wg2::DynamicsData<wg2::Interval, 2> data(chain.dof());
//   wg2::ComputeDynamics(chain, q, dq, &data);
//   // |dM/dt|_11 <= abs(data.Mdot(0, 0)).upper() for every (q, dq) in the box.
//   if (wg2::CertainlyPositive(data.M(0, 0))) { ... }   // never `if (x > 0)`: it does not compile
//
// Why this is rigorous:
//  1. + - * / and sqrt are Boost.Interval's (boost::numeric::interval<double>) with the
//     rounded_arith_opp policy under save_state: every operation sets the FPU to round upward, gets
//     an upper bound as RU(x op y) and a lower bound as -RU(-x op y), and restores the caller's
//     rounding mode afterwards. IEEE 754 makes these operations correctly rounded in every mode, so
//     each result is the exact set image rounded outward. Inclusion is preserved through any
//     expression, in any evaluation order (Eigen may reorder sums: it does not matter). Each
//     primitive reads its operands through volatiles, so that the compiler can neither fold it nor
//     reuse a value computed in another mode (GCC's -frounding-math is documented as incomplete,
//     and was seen to do the latter). A long double or a large integer is converted to the two
//     doubles around it by an exact comparison, independent of the rounding mode.
//  2. sin and cos: glibc's sin/cos are not correctly rounded, in any mode, so calling them in
//     downward or upward mode (what Boost's rounded_transc_std / _opp assume gives bounds) does not
//     give bounds, and rounded_transc_exact does not even try: none of Boost's transcendental
//     policies is rigorous here (tests/observer/interval_test.cc counts the misses of the naive
//     one: about half of its 200k test arguments). The policy below evaluates std::sin and
//     std::cos at round-to-nearest (switching the mode around the call), widens the result c by
//     kTrigWidenUlps = 3 steps of std::nextafter outward and clamps to [-1, 1]. The glibc manual
//     ("Known Maximum Errors in Math Functions") lists the maximum error of sin and cos on x86_64
//     as 1 ulp. glibc measures that error against the correctly rounded result RN(r) of the exact
//     value r, in ulps of RN(r): c may be one ulp from RN(r), and r is up to half an ulp beyond
//     RN(r), so |r - c| <= 1.5 ulp. One nextafter step does not cover that even inside a binade
//     (c = RN(r) - ulp, r = RN(r) + 0.4 ulp); when RN(r) is a power of two and c lies below it,
//     the steps at c are half an ulp of RN(r) and reaching r can take three. Three steps always
//     cover it. (The comments of glibc's dbl-64 sin/cos claim < 0.55 ulp of the exact value, so
//     the margin is large.) The monotone pieces and the range reduction are Boost's transc.hpp:
//     x is shifted by n * [2pi], n an integer and [2pi] an interval of two exact doubles around
//     2pi (pi_d_l, pi_d_u in constants.hpp), which is rigorous for any n; the pieces of cos are
//     chosen by comparing with the rounded bounds of pi, and sin(x) = cos(x - [pi/2]). One
//     subtlety: the reduced lower bound l can come out up to an ulp of n * 2pi below 0, where cos
//     is not decreasing; the first piece then returns cos_up(l), which is 1 (the true maximum) for
//     |l| < 1e-8. That holds while n * 2pi < ~4e7, so arguments with |x| > kMaxTrigArgument = 1e6
//     (and infinite ones, and intervals wider than 2pi) return [-1, 1] without reduction.
//  3. Because each operation's bounds are the directed roundings of the exact extremes, an
//     interval op also encloses the round-to-nearest double result of the same op at any point of
//     its inputs; the sin/cos margin also covers glibc's double result. So the interval dynamics
//     enclose the double dynamics computed in the same operation order, up to Eigen reordering
//     sums.
//  4. An Interval never holds NaN: any operation whose Boost result would (0 * inf, x / [0, 0], a
//     NaN or infinite double converted implicitly) gives the whole line [-inf, +inf] instead, which
//     encloses everything and certifies nothing: every Certainly* predicate is false on it.
//
// Every translation unit that includes this header MUST be compiled with -frounding-math (the
// CMake target wg2_interval adds it to whoever links it). It is GCC's switch for code that changes
// the rounding mode; without it g++ -O2 may fold floating-point expressions at round-to-nearest and
// move them across the fesetround calls (plain Boost.Interval then computes 1/3 with width 0).
// The volatiles of the policy below are a second line of defence for the primitives, because GCC
// documents the flag as incomplete; they do not cover everything (e.g. std::rint in the range
// reduction may be assumed to round to nearest without the flag). g++ defines __ROUNDING_MATH__
// under -frounding-math, and this header refuses to compile without it; clang has no such macro.
// -ffast-math is refused too.
//
// Comparisons: Interval has no operator< <= > >= (they are deleted). For intervals "a < b"
// has three answers (certainly, possibly, certainly not); a bool operator would have to pick one
// silently, and templated code that branches with `if (x < y)` would then take one branch for a
// whole box where both are taken. Use CertainlyLess / PossiblyLess and friends, which say which
// question they answer; a compile error marks every place that needs that decision. == is kept,
// with the one sound meaning "certainly equal" (both the same point), because Eigen needs it.
//
// Division by an interval that contains 0 (including [0, 0] and a double 0) returns the whole line:
// the quotient is unbounded (or undefined), and nothing certain can be concluded from it. Boost's
// finer rule (x / [0, b] = [x.lower / b, +inf] for x > 0) is not used: callers that divide must
// check CertainlyNonzero(y) first if they want a useful result.
//
// sqrt of an interval that reaches below 0 encloses sqrt over the non-negative part only (Boost's
// rule: sqrt([-1, 4]) = [0, 2]), and sqrt of a certainly negative interval is the whole line. The
// first is what callers want when the exact value is known to be >= 0 and the enclosure spills
// below 0; when that is not known, check CertainlyNonNegative first.
//
// Only sin, cos, sqrt, square and abs are provided: no other transcendental is rigorous here, so
// none is exposed (exp(x) on an Interval does not compile). They are hidden friends, found by ADL
// (`using std::sin; sin(x)`), never by ordinary lookup, so they cannot hide std::abs and friends.
#ifndef WG2_OBSERVER_MATH_INTERVAL_H_
#define WG2_OBSERVER_MATH_INTERVAL_H_

#if defined(__FAST_MATH__)
#error "observer/math/interval.h needs IEEE semantics: do not compile it with -ffast-math"
#endif
#if defined(__GNUC__) && !defined(__clang__) && !defined(__ROUNDING_MATH__)
#error "observer/math/interval.h needs -frounding-math: link the wg2_interval target"
#endif

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <boost/numeric/interval.hpp>

#include "observer/math/scalar.h"

namespace wg2 {

namespace interval_internal {

namespace bi = boost::numeric::interval_lib;

// Outward widening of glibc's round-to-nearest sin/cos, in nextafter steps (file comment, 2).
inline constexpr int kTrigWidenUlps = 3;
// Beyond this |x| [rad], sin and cos return [-1, 1] (file comment, 2).
inline constexpr double kMaxTrigArgument = 1e6;

// Boost's rounded_arith_opp (the FPU is switched to upward rounding for each interval operation;
// an upper bound is RU(x op y), a lower bound -RU(-x op y)), with each primitive's operands read
// through volatiles, plus rigorous sin/cos. The volatiles are not decoration: -frounding-math is
// documented by GCC as incomplete, and g++ -O2 was seen to reuse a conversion made at
// round-to-nearest (in Boost's NaN check) as the upward-rounded one. A volatile load cannot be
// folded, reused, or moved across the fesetround calls of save_state, so every operation runs in
// the mode it was written for. Boost's transc.hpp cos/sin call cos_down/cos_up on the ends of the
// monotone pieces, and fmod (its range reduction) calls div_down and int_down.
struct RoundedArithWidenedTrig : bi::rounded_arith_opp<double> {
  double add_down(const double& x, const double& y) { return -Store(-Load(x) - Load(y)); }
  double add_up(const double& x, const double& y) { return Store(Load(x) + Load(y)); }
  double sub_down(const double& x, const double& y) { return -Store(Load(y) - Load(x)); }
  double sub_up(const double& x, const double& y) { return Store(Load(x) - Load(y)); }
  double mul_down(const double& x, const double& y) { return -Store(Load(x) * -Load(y)); }
  double mul_up(const double& x, const double& y) { return Store(Load(x) * Load(y)); }
  double div_down(const double& x, const double& y) { return -Store(Load(x) / -Load(y)); }
  double div_up(const double& x, const double& y) { return Store(Load(x) / Load(y)); }
  // sqrt is correctly rounded in every mode (IEEE 754).
  double sqrt_down(const double& x) { return InMode(&downward, Sqrt, x); }
  double sqrt_up(const double& x) { return Store(std::sqrt(Load(x))); }
  // rint rounds in the current (upward) mode: ceil.
  double int_down(const double& x) { return -Store(std::rint(-Load(x))); }
  double int_up(const double& x) { return Store(std::rint(Load(x))); }
  // A midpoint, not a bound, so it need not be the nearest one: x/2 + y/2 at upward rounding (the
  // halves are exact but for subnormals, where the clamp keeps it in [x, y]; it cannot overflow). No
  // mode switch: inside an UpwardRoundingScope two fesetround per midpoint were a fifth of a
  // search's time, and outside one the policy has set upward already, so the value is the same.
  double median(const double& x, const double& y) {
    const double m = Store(Load(x) / 2 + Load(y) / 2);
    return m < x ? x : (m > y ? y : m);  // NaN (x or y infinite of opposite signs) stays NaN
  }

  // The 1-ulp bound of the file comment is glibc's round-to-nearest one.
  double sin_down(const double& x) { return WidenDown(InMode(&to_nearest, Sin, x)); }
  double sin_up(const double& x) { return WidenUp(InMode(&to_nearest, Sin, x)); }
  double cos_down(const double& x) { return WidenDown(InMode(&to_nearest, Cos, x)); }
  double cos_up(const double& x) { return WidenUp(InMode(&to_nearest, Cos, x)); }

 private:
  static double Load(const double& x) {
    const volatile double v = x;
    return v;
  }
  // Stores the result before the caller can switch the mode back.
  static double Store(double r) {
    const volatile double v = r;
    return v;
  }
  static double Sqrt(double x) { return std::sqrt(x); }
  static double Sin(double x) { return std::sin(x); }
  static double Cos(double x) { return std::cos(x); }
  // f(x) with the FPU switched to the mode set_mode selects (downward, to_nearest), then back to
  // upward, the invariant of rounded_arith_opp.
  double InMode(void (*set_mode)(), double (*f)(double), const double& x) {
    set_mode();
    const double r = Store(f(Load(x)));
    this->upward();
    return r;
  }
  // nextafter is exact in every rounding mode.
  static double WidenDown(double c) {
    for (int i = 0; i < kTrigWidenUlps; ++i) c = std::nextafter(c, -2.0);
    return std::max(c, -1.0);
  }
  static double WidenUp(double c) {
    for (int i = 0; i < kTrigWidenUlps; ++i) c = std::nextafter(c, 2.0);
    return std::min(c, 1.0);
  }
};

// How many UpwardRoundingScope objects are alive on this thread (the FPU mode is per thread).
inline thread_local int upward_scope_depth = 0;

// Boost's save_state (read the caller's mode, switch to upward for the operation, restore it after)
// except inside an UpwardRoundingScope, where the mode already is upward between operations and is
// left so: two fesetround and a fegetround per operation were 87% of a branch-and-bound's time.
template <class Rounding>
struct SaveStateUnlessScoped : Rounding {
  typename Rounding::rounding_mode mode{};
  bool restore = false;
  SaveStateUnlessScoped() {
    if (upward_scope_depth > 0) return;
    this->get_rounding_mode(mode);
    this->init();  // upward
    restore = true;
  }
  ~SaveStateUnlessScoped() {
    if (restore) this->set_rounding_mode(mode);
  }
  typedef bi::detail::save_state_unprotected<Rounding> unprotected_rounding;
};

// checking_base: empty intervals are NaN pairs and no operation throws; Interval maps them to the
// whole line.
using Policies = bi::policies<SaveStateUnlessScoped<RoundedArithWidenedTrig>, bi::checking_base<double>>;

}  // namespace interval_internal

// The FPU rounds upward from construction to destruction, and the interval operations in between
// neither switch nor restore it (each primitive leaves it upward: those that need another mode, sqrt
// down, sin and cos, switch back before they return), which makes a kernel of interval
// arithmetic several times faster. Sound only for code that does nothing but interval arithmetic:
// a double computed inside rounds upward. Double code called from inside (an eigen-solver choosing
// a shift) goes in a NearestRoundingSection. Scopes nest; the outermost restores the caller's mode.
class UpwardRoundingScope {
 public:
  UpwardRoundingScope() {
    if (interval_internal::upward_scope_depth++ == 0) {
      rounding_.get_rounding_mode(caller_mode_);
      rounding_.upward();
    }
  }
  ~UpwardRoundingScope() {
    if (--interval_internal::upward_scope_depth == 0) rounding_.set_rounding_mode(caller_mode_);
  }
  UpwardRoundingScope(const UpwardRoundingScope&) = delete;
  UpwardRoundingScope& operator=(const UpwardRoundingScope&) = delete;

 private:
  interval_internal::RoundedArithWidenedTrig rounding_;
  interval_internal::RoundedArithWidenedTrig::rounding_mode caller_mode_{};
};

// Inside an UpwardRoundingScope: round-to-nearest until destruction, and interval operations back
// to saving and restoring the mode themselves, as outside any scope; then upward again.
class NearestRoundingSection {
 public:
  NearestRoundingSection() : depth_(interval_internal::upward_scope_depth) {
    interval_internal::upward_scope_depth = 0;
    rounding_.get_rounding_mode(mode_);
    rounding_.to_nearest();
  }
  ~NearestRoundingSection() {
    rounding_.set_rounding_mode(mode_);
    interval_internal::upward_scope_depth = depth_;
  }
  NearestRoundingSection(const NearestRoundingSection&) = delete;
  NearestRoundingSection& operator=(const NearestRoundingSection&) = delete;

 private:
  int depth_;
  interval_internal::RoundedArithWidenedTrig rounding_;
  interval_internal::RoundedArithWidenedTrig::rounding_mode mode_{};
};

// A closed interval [lower, upper] of reals with double bounds, lower <= upper, possibly infinite
// bounds, never NaN. The default value is [0, 0], like 0.0.
class Interval {
 public:
  using Base = boost::numeric::interval<double, interval_internal::Policies>;

  Interval() = default;

  // The exact value of an arithmetic type as an interval: a point for double (and float, and
  // integers up to 2^53), the two doubles around it otherwise (long double, large integers).
  // Implicit so that `x + 1.0` and Eigen's Scalar(0) work, and restricted to arithmetic types so
  // that Eigen expressions never convert to an Interval (that is what makes Boost's own interval
  // ambiguous in Eigen products). A NaN or infinite value gives the whole line.
  template <typename T,
            std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Interval(T value)  // NOLINT(google-explicit-constructor)
      : base_(FromValue(value)) {}

  // [lo, hi], rounded outward when lo or hi is not a double (long double, large integers). Throws
  // std::invalid_argument when a bound is NaN, lo > hi, lo = +inf or hi = -inf.
  template <typename L, typename H,
            std::enable_if_t<std::is_arithmetic_v<L> && !std::is_same_v<L, bool> &&
                                 std::is_arithmetic_v<H> && !std::is_same_v<H, bool>,
                             int> = 0>
  Interval(L lo, H hi) : base_(FromBounds(lo, hi)) {}

  // From a Boost interval with these policies; a NaN (empty) one becomes the whole line.
  explicit Interval(const Base& base) : base_(Normalize(base)) {}

  // [-inf, +inf].
  static Interval Whole() { return Interval(Base::whole()); }

  double lower() const { return base_.lower(); }
  double upper() const { return base_.upper(); }
  // A midpoint within an ulp of the exact one (not a bound: for choosing a branch, a sample point or
  // the centre of a radius only), the same inside and outside an UpwardRoundingScope.
  // NaN for the whole line, +-inf for a half-infinite interval.
  double mid() const { return boost::numeric::median(base_); }
  // A radius, rounded upward, such that [mid() - rad(), mid() + rad()] contains the interval
  // (NaN for the whole line).
  double rad() const {
    Base::traits_type::rounding rnd;  // sets upward rounding, restores the caller's on exit
    const double m = mid();
    return std::max(rnd.sub_up(m, lower()), rnd.sub_up(upper(), m));
  }
  // upper - lower, rounded upward.
  double width() const { return boost::numeric::width(base_); }
  const Base& base() const { return base_; }

  Interval operator-() const { return Interval(-base_); }
  Interval operator+() const { return *this; }

  friend Interval operator+(const Interval& a, const Interval& b) {
    return Interval(a.base_ + b.base_);
  }
  friend Interval operator-(const Interval& a, const Interval& b) {
    return Interval(a.base_ - b.base_);
  }
  friend Interval operator*(const Interval& a, const Interval& b) {
    return Interval(a.base_ * b.base_);
  }
  // Whole line when b contains 0 (file comment).
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (b.lower() <= 0.0 && b.upper() >= 0.0) return Whole();
    return Interval(a.base_ / b.base_);
  }
  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }
  Interval& operator*=(const Interval& b) { return *this = *this * b; }
  Interval& operator/=(const Interval& b) { return *this = *this / b; }

  // No ordering (file comment): use the Certainly* / Possibly* functions.
  friend bool operator<(const Interval&, const Interval&) = delete;
  friend bool operator<=(const Interval&, const Interval&) = delete;
  friend bool operator>(const Interval&, const Interval&) = delete;
  friend bool operator>=(const Interval&, const Interval&) = delete;
  // Equality exists only because Eigen's matrix-vector product compiles `imag(alpha) == 0` (and
  // never evaluates it for a real scalar). It answers "certainly equal": both are the same single
  // point, so a skipped zero term is really zero; != is its negation, "possibly different". Use
  // CertainlyEqual (or Identical for the same set) in our code.
  friend bool operator==(const Interval& a, const Interval& b) {
    return a.lower() == a.upper() && b.lower() == b.upper() && a.lower() == b.lower();
  }
  friend bool operator!=(const Interval& a, const Interval& b) { return !(a == b); }

  // Rigorous elementary functions, found by ADL.
  friend Interval sqrt(const Interval& x) {
    if (x.upper() < 0.0) return Whole();
    return Interval(boost::numeric::sqrt(x.base_));
  }
  friend Interval square(const Interval& x) { return Interval(boost::numeric::square(x.base_)); }
  friend Interval abs(const Interval& x) { return Interval(boost::numeric::abs(x.base_)); }
  friend Interval sin(const Interval& x) {
    if (!TrigReducible(x)) return Interval(Base(-1.0, 1.0, true));
    return Interval(boost::numeric::sin(x.base_));
  }
  friend Interval cos(const Interval& x) {
    if (!TrigReducible(x)) return Interval(Base(-1.0, 1.0, true));
    return Interval(boost::numeric::cos(x.base_));
  }

  // "[lower, upper]" with 17 significant digits, which read back as the same doubles.
  friend std::ostream& operator<<(std::ostream& os, const Interval& x) {
    std::ostringstream s;
    s << std::setprecision(std::numeric_limits<double>::max_digits10) << '[' << x.lower() << ", "
      << x.upper() << ']';
    return os << s.str();
  }

 private:
  // The two doubles around v (v itself when it is a double). The conversion may round either way
  // (whatever the mode, or the compiler, did); the exact long-double comparison then says on which
  // side v lies. Every integer of up to 64 bits is exact in a long double.
  static Base Bracket(long double lo, long double hi) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double l = static_cast<double>(lo), u = static_cast<double>(hi);
    return Base(static_cast<long double>(l) > lo ? std::nextafter(l, -kInf) : l,
                static_cast<long double>(u) < hi ? std::nextafter(u, kInf) : u, true);
  }

  template <typename T>
  static Base FromValue(T value) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) return Base::whole();
    }
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, float>) {
      return Base(static_cast<double>(value));  // exact
    } else {
      return Bracket(static_cast<long double>(value), static_cast<long double>(value));
    }
  }

  template <typename L, typename H>
  static Base FromBounds(L lo, H hi) {
    const bool nan = IsNan(lo) || IsNan(hi);
    if (nan || !(lo <= hi) || IsPosInf(lo) || IsNegInf(hi)) {
      std::ostringstream message;
      message << std::setprecision(std::numeric_limits<long double>::max_digits10)
              << "wg2::Interval(lo, hi): invalid bounds lo = " << lo << ", hi = " << hi << ": "
              << (nan           ? "a bound is NaN"
                  : !(lo <= hi) ? "lo > hi"
                                : "an infinite bound on the wrong side");
      throw std::invalid_argument(message.str());
    }
    return Bracket(static_cast<long double>(lo), static_cast<long double>(hi));
  }

  template <typename T>
  static bool IsNan(T v) {
    if constexpr (std::is_floating_point_v<T>) return std::isnan(v);
    return false;
  }
  template <typename T>
  static bool IsPosInf(T v) {
    if constexpr (std::is_floating_point_v<T>) return std::isinf(v) && v > 0;
    return false;
  }
  template <typename T>
  static bool IsNegInf(T v) {
    if constexpr (std::is_floating_point_v<T>) return std::isinf(v) && v < 0;
    return false;
  }

  static Base Normalize(const Base& b) {
    if (std::isnan(b.lower()) || std::isnan(b.upper())) return Base::whole();
    return b;
  }

  // Boost's reduction is sound for these arguments (file comment, 2); wider than 2pi is [-1, 1].
  static bool TrigReducible(const Interval& x) {
    return std::fabs(x.lower()) <= interval_internal::kMaxTrigArgument &&
           std::fabs(x.upper()) <= interval_internal::kMaxTrigArgument &&
           x.width() < 2.0 * boost::numeric::interval_lib::constants::pi_lower<double>();
  }

  Base base_;
};

// ---- Set relations ----

// v in x, compared exactly (a double converts to long double exactly).
inline bool Contains(const Interval& x, long double v) {
  return static_cast<long double>(x.lower()) <= v && v <= static_cast<long double>(x.upper());
}
// a is a subset of b.
inline bool Subset(const Interval& a, const Interval& b) {
  return b.lower() <= a.lower() && a.upper() <= b.upper();
}
// Same set (same bounds). Not a numerical equality: [0, 1] and [0, 1] are identical, yet two
// reals taken from them need not be equal.
inline bool Identical(const Interval& a, const Interval& b) {
  return a.lower() == b.lower() && a.upper() == b.upper();
}
// The smallest interval containing a and b.
inline Interval Hull(const Interval& a, const Interval& b) {
  return Interval(
      Interval::Base(std::min(a.lower(), b.lower()), std::max(a.upper(), b.upper()), true));
}
// a intersected with b; nullopt when they are disjoint.
inline std::optional<Interval> Intersection(const Interval& a, const Interval& b) {
  const double lo = std::max(a.lower(), b.lower());
  const double hi = std::min(a.upper(), b.upper());
  if (lo > hi) return std::nullopt;
  return Interval(Interval::Base(lo, hi, true));
}

// ---- Comparisons that say which question they answer ----
// Certainly*(a, b): true for every a' in a and b' in b. Possibly*(a, b): true for some pair; it is
// the negation of the opposite Certainly*.

inline bool CertainlyLess(const Interval& a, const Interval& b) { return a.upper() < b.lower(); }
inline bool CertainlyLessEqual(const Interval& a, const Interval& b) {
  return a.upper() <= b.lower();
}
inline bool CertainlyGreater(const Interval& a, const Interval& b) { return CertainlyLess(b, a); }
inline bool CertainlyGreaterEqual(const Interval& a, const Interval& b) {
  return CertainlyLessEqual(b, a);
}
inline bool PossiblyLess(const Interval& a, const Interval& b) {
  return !CertainlyGreaterEqual(a, b);
}
inline bool PossiblyLessEqual(const Interval& a, const Interval& b) {
  return !CertainlyGreater(a, b);
}
inline bool PossiblyGreater(const Interval& a, const Interval& b) {
  return !CertainlyLessEqual(a, b);
}
inline bool PossiblyGreaterEqual(const Interval& a, const Interval& b) {
  return !CertainlyLess(a, b);
}

// Every a' in a equals every b' in b: a and b are the same single point.
inline bool CertainlyEqual(const Interval& a, const Interval& b) { return a == b; }
inline bool PossiblyEqual(const Interval& a, const Interval& b) {
  return a.lower() <= b.upper() && b.lower() <= a.upper();
}

inline bool CertainlyPositive(const Interval& x) { return x.lower() > 0.0; }
inline bool CertainlyNegative(const Interval& x) { return x.upper() < 0.0; }
inline bool CertainlyNonNegative(const Interval& x) { return x.lower() >= 0.0; }
inline bool CertainlyNonPositive(const Interval& x) { return x.upper() <= 0.0; }
inline bool CertainlyNonzero(const Interval& x) {
  return CertainlyPositive(x) || CertainlyNegative(x);
}
inline bool PossiblyPositive(const Interval& x) { return !CertainlyNonPositive(x); }
inline bool PossiblyNegative(const Interval& x) { return !CertainlyNonNegative(x); }
inline bool PossiblyZero(const Interval& x) { return !CertainlyNonzero(x); }

// ---- Boxes ----

// The box [lo, hi] (one interval per entry). Throws std::invalid_argument when the sizes differ or
// an entry has lo > hi or a NaN bound (the message names the entry).
template <int N>
VectorN<Interval, N> MakeBox(const VectorN<double, N>& lo, const VectorN<double, N>& hi) {
  if (lo.size() != hi.size()) {
    throw std::invalid_argument("wg2::MakeBox: lo has " + std::to_string(lo.size()) +
                                " entries, hi has " + std::to_string(hi.size()));
  }
  VectorN<Interval, N> box(lo.size());
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    try {
      box(i) = Interval(lo(i), hi(i));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("wg2::MakeBox: entry " + std::to_string(i) + ": " + e.what());
    }
  }
  return box;
}

namespace interval_internal {

// The matrix of doubles with the shape of the Interval matrix Derived.
template <typename Derived>
using DoublesLike = Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime>;

// f(entry) for each entry of a matrix of Interval.
template <typename Derived, typename F>
DoublesLike<Derived> EntryWise(const Eigen::MatrixBase<Derived>& x, F f) {
  static_assert(std::is_same_v<typename Derived::Scalar, Interval>,
                "wg2::Mid and wg2::Width take a matrix of Interval");
  return x.unaryExpr(f);
}

}  // namespace interval_internal

// Entry-wise midpoints (for sample points and branches, not bounds).
template <typename Derived>
interval_internal::DoublesLike<Derived> Mid(const Eigen::MatrixBase<Derived>& x) {
  return interval_internal::EntryWise(x, [](const Interval& v) { return v.mid(); });
}

// Entry-wise widths, rounded upward.
template <typename Derived>
interval_internal::DoublesLike<Derived> Width(const Eigen::MatrixBase<Derived>& x) {
  return interval_internal::EntryWise(x, [](const Interval& v) { return v.width(); });
}

// Midpoint as the double representative (observer/math/scalar.h): for choosing a branch only.
template <>
struct ScalarTraits<Interval> {
  static double Value(const Interval& x) { return x.mid(); }
};

}  // namespace wg2

namespace Eigen {

template <>
struct NumTraits<wg2::Interval> {
  using Real = wg2::Interval;
  using NonInteger = wg2::Interval;
  using Nested = wg2::Interval;
  using Literal = wg2::Interval;

  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    // A Boost interval operation: fegetround plus a few fesetround calls around 2 (add) to 4 (mul)
    // double operations. Only Eigen's evaluate-or-nest heuristics read these.
    ReadCost = 2,
    AddCost = 8,
    MulCost = 16
  };

  static inline Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(1e-12); }
  static inline Real highest() { return Real((std::numeric_limits<double>::max)()); }
  static inline Real lowest() { return Real(-(std::numeric_limits<double>::max)()); }
  static inline int digits10() { return std::numeric_limits<double>::digits10; }
  static inline int digits() { return std::numeric_limits<double>::digits; }
  static inline int min_exponent() { return std::numeric_limits<double>::min_exponent; }
  static inline int max_exponent() { return std::numeric_limits<double>::max_exponent; }
  // An Interval holds neither +inf as a value nor NaN (it would be the whole line): an Eigen
  // algorithm that needs them has no meaning on intervals, so they do not compile.
  static Real infinity() = delete;
  static Real quiet_NaN() = delete;
};

}  // namespace Eigen

#endif  // WG2_OBSERVER_MATH_INTERVAL_H_
