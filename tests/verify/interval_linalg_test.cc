// Property tests of verify/interval_linalg.h: every bound holds for sampled members of random
// interval matrices (soundness) and is close for narrow ones (tightness); each refusal (-inf) is
// legitimate.
#include "verify/interval_linalg.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "tests/verify/verify_test_support.h"

namespace wg2::verify {
namespace {

constexpr int kMatrices = 300;
constexpr int kMembers = 60;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A bound of a narrow (1e-12 relative) enclosure is within this of the exact value, relative to
// the matrix's norm.
constexpr double kTightness = 1e-9;

struct RandomInterval {
  IntervalMatrix a;            // symmetric enclosure
  Eigen::MatrixXd mid;  // its centre
};

// A random symmetric matrix with eigenvalues spread over [-1, 2] (some positive definite cases
// guaranteed by shifting), widened entry-wise by a log-uniform relative radius.
RandomInterval Random(std::mt19937_64& rng, int n, double shift, double radius) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = normal(rng);
  Eigen::MatrixXd m = 0.5 * (g + g.transpose()) + shift * Eigen::MatrixXd::Identity(n, n);
  RandomInterval out{IntervalMatrix(n, n), m};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      const double r = radius * (1.0 + std::fabs(m(i, j)));
      out.a(i, j) = out.a(j, i) = Interval(m(i, j) - r, m(i, j) + r);
    }
  }
  return out;
}

// A random symmetric member of the enclosure.
Eigen::MatrixXd Member(const IntervalMatrix& a, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      const Interval& x = a(i, j);
      // Corners more often than the interior: that is where eigenvalues are extreme.
      const double u = unit(rng);
      const double t = u < 0.3 ? 0.0 : u < 0.6 ? 1.0 : unit(rng);
      m(i, j) = m(j, i) = x.lower() + t * (x.upper() - x.lower());
    }
  }
  return m;
}

TEST(IntervalLinalg, LambdaMinLowerBoundHoldsForEveryMember) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int proven = 0;
  for (int k = 0; k < kMatrices; ++k) {
    const int n = 2 + k % 4;
    const double radius = std::pow(10.0, -12.0 + 11.0 * unit(rng));
    const RandomInterval r = Random(rng, n, 3.0 * unit(rng), radius);
    const double lb = LambdaMinLowerBound(r.a);
    if (std::isfinite(lb)) ++proven;
    for (int s = 0; s < kMembers; ++s) {
      ASSERT_LE(lb, testing::LambdaMin(Member(r.a, rng))) << "matrix " << k << ", radius " << radius;
    }
  }
  EXPECT_GT(proven, kMatrices * 9 / 10) << "almost every enclosure has a finite bound";
}

TEST(IntervalLinalg, LambdaMinLowerBoundIsTightForNarrowEnclosures) {
  std::mt19937_64 rng(12);
  for (int k = 0; k < kMatrices; ++k) {
    const int n = 2 + k % 4;
    const RandomInterval r = Random(rng, n, 0.0, 1e-12);
    const double exact = testing::LambdaMin(r.mid);
    const double lb = LambdaMinLowerBound(r.a);
    EXPECT_LE(lb, exact);
    EXPECT_GE(lb, exact - kTightness * (1.0 + r.mid.norm())) << "matrix " << k;
  }
}

// With `enough` (the lowest of a cell's vertices so far): a bound below it is the one without it,
// to the bit; at or above it, it is still a lower bound, and the one without it is too.
TEST(IntervalLinalg, BoundsStopAtEnoughWithoutChangingABoundBelowIt) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int stopped = 0, unchanged = 0;
  for (int k = 0; k < kMatrices; ++k) {
    const int n = 2 + k % 4;
    const double radius = std::pow(10.0, -6.0 + 5.0 * unit(rng));
    const RandomInterval a = Random(rng, n, 3.0 * unit(rng), radius);
    const RandomInterval b = Random(rng, n, 4.0 + n, radius);
    const CentredEnclosure ca = CentredEnclosure::Constant(a.a), cb = CentredEnclosure::Constant(b.a);
    const double attained = testing::LambdaMin(a.mid);
    const double full = LambdaMinLowerBound(ca);
    const double full_pencil = GeneralizedLambdaMinLowerBound(ca, cb);
    for (const double enough : {attained + 1.0, attained, 0.5 * (attained + full), full, full - 1.0}) {
      const double bound = LambdaMinLowerBound(ca, enough);
      EXPECT_LE(bound, attained) << "matrix " << k;
      if (bound < enough) {
        EXPECT_EQ(bound, full) << "matrix " << k << ", enough " << enough;
        ++unchanged;
      } else {
        EXPECT_GE(full, enough) << "matrix " << k;
        EXPECT_LE(bound, full) << "matrix " << k << ": a stopped refinement is not tighter";
        ++stopped;
      }
      const double pencil = GeneralizedLambdaMinLowerBound(ca, cb, enough);
      if (pencil < enough) {
        EXPECT_EQ(pencil, full_pencil) << "matrix " << k << ", enough " << enough;
      } else {
        EXPECT_GE(full_pencil, enough) << "matrix " << k;
        EXPECT_LE(pencil, full_pencil) << "matrix " << k;
      }
    }
  }
  EXPECT_GT(stopped, kMatrices) << "the targets at and below the bound stop the refinement";
  EXPECT_GT(unchanged, kMatrices) << "the targets above the bound leave it as it is";
}

TEST(IntervalLinalg, CertainlyPositiveDefiniteOnlyWhenEveryMemberIs) {
  std::mt19937_64 rng(13);
  int positive = 0;
  for (int k = 0; k < kMatrices; ++k) {
    const RandomInterval r = Random(rng, 2 + k % 3, 2.0, 1e-3);
    if (!CertainlyPositiveDefinite(r.a)) continue;
    ++positive;
    for (int s = 0; s < kMembers; ++s) ASSERT_GT(testing::LambdaMin(Member(r.a, rng)), 0.0);
  }
  EXPECT_GT(positive, 10);
  // A matrix that contains a singular member is refused.
  IntervalMatrix singular(2, 2);
  singular << Interval(1.0), Interval(0.999, 1.001), Interval(0.999, 1.001), Interval(1.0);
  EXPECT_FALSE(CertainlyPositiveDefinite(singular));
  EXPECT_LE(LambdaMinLowerBound(singular), 0.0);
}

TEST(IntervalLinalg, GeneralizedBoundHoldsForEveryMemberPair) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < kMatrices; ++k) {
    const int n = 2 + k % 3;
    const double radius = std::pow(10.0, -12.0 + 10.0 * unit(rng));
    const RandomInterval a = Random(rng, n, 0.0, radius);
    const RandomInterval b = Random(rng, n, 4.0 + n, radius);
    const double lb = GeneralizedLambdaMinLowerBound(a.a, b.a);
    for (int s = 0; s < kMembers; ++s) {
      const Eigen::MatrixXd bm = Member(b.a, rng);
      if (!(testing::LambdaMin(bm) > 0.0)) continue;
      ASSERT_LE(lb, testing::GeneralizedLambdaMin(Member(a.a, rng), bm)) << "pair " << k;
    }
    if (radius < 1e-10) {
      const double exact = testing::GeneralizedLambdaMin(a.mid, b.mid);
      EXPECT_GE(lb, exact - kTightness * (1.0 + std::fabs(exact))) << "pair " << k;
    }
  }
}

TEST(IntervalLinalg, GeneralizedBoundNeedsAPositiveDefiniteB) {
  IntervalMatrix a = IntervalIdentity(2);
  IntervalMatrix b(2, 2);
  b << Interval(1.0), Interval(0.0), Interval(0.0), Interval(-1e-3, 1e-3);
  EXPECT_EQ(GeneralizedLambdaMinLowerBound(a, b), -kInf);
}

TEST(IntervalLinalg, RayleighQuotientBoundsLambdaMinFromAbove) {
  std::mt19937_64 rng(15);
  for (int k = 0; k < kMatrices; ++k) {
    const int n = 2 + k % 3;
    const RandomInterval a = Random(rng, n, 0.0, 1e-9);
    const RandomInterval b = Random(rng, n, 4.0 + n, 1e-9);
    const EigenEstimate e = GeneralizedLambdaMinEstimate(a.mid, b.mid);
    ASSERT_TRUE(e.ok);
    const double ub = RayleighQuotientUpperBound(a.a, b.a, e.vector);
    for (int s = 0; s < 10; ++s) {
      EXPECT_GE(ub, testing::GeneralizedLambdaMin(Member(a.a, rng), Member(b.a, rng)));
    }
    EXPECT_LE(ub, e.value + 1e-7 * (1.0 + std::fabs(e.value)));
  }
}

TEST(IntervalLinalg, InverseEnclosureContainsEveryMembersInverse) {
  std::mt19937_64 rng(16);
  for (int k = 0; k < kMatrices; ++k) {
    const int n = 2 + k % 3;
    const RandomInterval a = Random(rng, n, 3.0 + n, 1e-6);
    const IntervalMatrix inv = InverseEnclosure(a.a);
    for (int s = 0; s < 20; ++s) {
      const Eigen::MatrixXd m = Member(a.a, rng).inverse();
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) ASSERT_TRUE(Contains(inv(i, j), m(i, j))) << k;
    }
  }
}

TEST(IntervalLinalg, CentredFormsAreEnclosuresToo) {
  // F(q) = C + q S over q in [-w, w], centre 0: centre = C, slope = S, offset [-w, w].
  std::mt19937_64 rng(17);
  for (int k = 0; k < 100; ++k) {
    const int n = 2 + k % 3;
    const RandomInterval c = Random(rng, n, 2.0, 1e-14);
    const RandomInterval s = Random(rng, n, 0.0, 1e-14);
    const double w = 0.1;
    CentredEnclosure f;
    f.centre = c.a;
    f.slopes = {s.a};
    f.offsets = {Interval(-w, w)};
    const double lb = LambdaMinLowerBound(f);
    for (int i = 0; i <= 50; ++i) {
      const double q = -w + 2.0 * w * i / 50;
      ASSERT_LE(lb, testing::LambdaMin(c.mid + q * s.mid)) << k;
    }
  }
}

}  // namespace
}  // namespace wg2::verify
