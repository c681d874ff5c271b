// The real-time dynamics calls allocate nothing on the fixed-size path (STYLE.md: "an allocation
// guard on real-time calls"; Drake's LimitMalloc). This binary (observer_allocation_test) counts
// heap allocations with tests/testing/allocation_counter.h: every form of operator new, and the C
// allocator itself, which Eigen's dynamic-size storage calls directly (in plain and in
// AddressSanitizer builds); the counter's own tests are here.
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "observer/chain.h"
#include "observer/dynamics.h"
#include "observer/robot_model.h"
#include "tests/testing/allocation_counter.h"
#include "tests/testing/test_models.h"

namespace wg2 {
namespace {

using testing::AllocationCounter;

// Calls per measurement: many states, so that a path that allocates only now and then is seen.
constexpr int kCalls = 1000;

// Where results go so that the compiler can drop neither the calls under test nor the allocations
// of the self-tests.
volatile double g_sink = 0.0;
void* volatile g_escape = nullptr;

struct AllocationCounts {
  long new_calls = 0, malloc_calls = 0;
};

// What `call(k)` for k = 0 .. kCalls - 1 allocates, counted at both levels.
template <typename Call>
AllocationCounts CountAllocations(const Call& call) {
  AllocationCounter counter;
  for (int k = 0; k < kCalls; ++k) call(k);
  return {counter.new_calls(), counter.malloc_calls()};
}

// Both counts zero: operator new and the C allocator (`what` names the call in a failure).
void ExpectNoAllocation(const AllocationCounts& counts, const std::string& what = "") {
  EXPECT_EQ(counts.new_calls, 0) << what;
  EXPECT_EQ(counts.malloc_calls, 0) << what;
}

// The counters see allocations at all: without these, counters that never count would let the
// zero-allocation tests pass vacuously.
TEST(AllocationCounter, SeesOperatorNew) {
  std::vector<double>* escaped = nullptr;
  long new_calls = 0, malloc_calls = 0;
  {
    AllocationCounter counter;
    escaped = new std::vector<double>(16, 1.0);  // the vector object and its buffer
    g_escape = escaped->data();
    new_calls = counter.new_calls();
    malloc_calls = counter.malloc_calls();
  }
  delete escaped;
  EXPECT_EQ(new_calls, 2);
  EXPECT_EQ(malloc_calls, 2);  // operator new takes its blocks from malloc
}

TEST(AllocationCounter, SeesOverAlignedNew) {
  struct alignas(64) Wide {
    double x[8];
  };
  AllocationCounter counter;
  Wide* wide = new Wide();
  g_escape = wide;
  delete wide;
  EXPECT_EQ(counter.new_calls(), 1);
  EXPECT_EQ(counter.malloc_calls(), 1);
}

// Eigen's heap storage bypasses operator new: only the malloc-level count sees it.
TEST(AllocationCounter, SeesEigenHeapStorage) {
  AllocationCounter counter;
  {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(64);
    g_escape = v.data();
  }
  EXPECT_EQ(counter.new_calls(), 0);
  EXPECT_EQ(counter.malloc_calls(), 1);
}

class FixedSizeAllocation : public ::testing::Test {
 protected:
  FixedSizeAllocation()
      : chain_(MakeChain<double, 2>(testing::Wg2ModelFromSpec())),
        data_(chain_.dof()),
        states_(testing::RandomStates(testing::Wg2ModelFromSpec(), kCalls, 3.0, 51)) {
    for (const testing::JointState& s : states_) {
      q_.emplace_back(s.q);
      dq_.emplace_back(s.dq);
    }
  }

  const Chain2d chain_;
  DynamicsData<double, 2> data_;  // constructed before counting, as in the observer's configure()
  std::vector<testing::JointState> states_;
  std::vector<Eigen::Vector2d> q_, dq_;
};

TEST_F(FixedSizeAllocation, ComputeDynamicsAllocatesNothing) {
  ExpectNoAllocation(CountAllocations([&](int k) {
    ComputeDynamics(chain_, q_[k], dq_[k], &data_);
    g_sink = data_.C_dq(0) + data_.G(1) + data_.Mdot(0, 1);
  }));
}

TEST_F(FixedSizeAllocation, ComputeMassMatrixAllocatesNothing) {
  ExpectNoAllocation(CountAllocations([&](int k) {
    ComputeMassMatrix(chain_, q_[k], &data_);
    g_sink = data_.M(0, 1);
  }));
}

TEST_F(FixedSizeAllocation, ComputeGravityAllocatesNothing) {
  ExpectNoAllocation(CountAllocations([&](int k) {
    ComputeGravity(chain_, q_[k], &data_);
    g_sink = data_.G(0);
  }));
}

TEST_F(FixedSizeAllocation, ComputeMassMatrixDerivativesAllocatesNothing) {
  ExpectNoAllocation(CountAllocations([&](int k) {
    ComputeMassMatrixDerivatives(chain_, q_[k], &data_);
    g_sink = data_.dM_dq[1](0, 0);
  }));
}

// The Eigen::Dynamic path (any joint count, buffers sized at construction of DynamicsData) must
// allocate nothing either. Eigen does not use operator new for its heap temporaries but malloc, so
// both are counted: a nested lazyProduct on dynamic sizes, e.g. Jw^T (I Jw), evaluates its inner
// product into a malloc'ed temporary on every call (n per ComputeMassMatrix, n + n (n + 1) per
// ComputeDynamics before dynamics.h evaluated each inner product into a DynamicsData buffer).
struct ModelCase {
  const char* name;
  RobotModel (*make)();
};
void PrintTo(const ModelCase& c, std::ostream* out) { *out << c.name; }

class DynamicSizeAllocation : public ::testing::TestWithParam<ModelCase> {};

TEST_P(DynamicSizeAllocation, AllocatesNothing) {
  const RobotModel model = GetParam().make();
  const ChainXd chain = MakeChain<double, Eigen::Dynamic>(model);
  DynamicsData<double, Eigen::Dynamic> data(chain.dof());
  const std::vector<testing::JointState> states = testing::RandomStates(model, kCalls, 3.0, 52);
  const AllocationCounts dynamics = CountAllocations([&](int k) {
    ComputeDynamics(chain, states[k].q, states[k].dq, &data);
    g_sink = data.C_dq(0) + data.G(0);
  });
  const AllocationCounts mass = CountAllocations([&](int k) {
    ComputeMassMatrix(chain, states[k].q, &data);
    g_sink = data.M(0, 0);
  });
  const AllocationCounts gravity = CountAllocations([&](int k) {
    ComputeGravity(chain, states[k].q, &data);
    g_sink = data.G(0);
  });
  std::printf(
      "[ allocations ] %s, Eigen::Dynamic, %d calls (operator new / malloc): "
      "ComputeDynamics %ld / %ld, ComputeMassMatrix %ld / %ld, ComputeGravity %ld / %ld\n",
      model.name.c_str(), kCalls, dynamics.new_calls, dynamics.malloc_calls, mass.new_calls,
      mass.malloc_calls, gravity.new_calls, gravity.malloc_calls);
  ExpectNoAllocation(dynamics, "ComputeDynamics");
  ExpectNoAllocation(mass, "ComputeMassMatrix");
  ExpectNoAllocation(gravity, "ComputeGravity");
}

INSTANTIATE_TEST_SUITE_P(TestModels, DynamicSizeAllocation,
                         ::testing::Values(ModelCase{"Wg2", &testing::Wg2ModelFromSpec},
                                           ModelCase{"ThreeDof", &testing::ThreeDofPrismaticArm}),
                         [](const ::testing::TestParamInfo<ModelCase>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace wg2
