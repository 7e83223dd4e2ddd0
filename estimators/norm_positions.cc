// The two passes of the Gauss-Helmert iteration over the positions (gauss_helmert.cc
// states the equations), a group of kLanes positions at a time.
//
// A group is one GCC vector of four doubles (Lanes): every operation on it is
// element by element, and nothing sums across lanes before LaneSum, so the bits do
// not depend on how the compiler maps it to registers. The kernels are compiled
// twice, for the x86-64 baseline (two SSE2 registers per group) and for AVX2 (one
// register), and the best the CPU has is chosen at run time; the file is built
// without FMA contraction (estimators/CMakeLists.txt), so both give the same bits.
#include "estimators/norm_positions.h"

#include <algorithm>
#include <cstring>

#if (defined(__x86_64__) || defined(__i386__))
#define MPCAL_NORM_POSITIONS_X86 1
#else
#define MPCAL_NORM_POSITIONS_X86 0
#endif

namespace mpcal::estimators {
namespace {

typedef double Lanes __attribute__((vector_size(NormPositions::kLanes * sizeof(double))));
static_assert(NormPositions::kLanes == 4, "LaneSum adds four lanes");
constexpr int kRows = NormPositions::kRows;
constexpr int kMisclosure = NormPositions::kMisclosure;

[[gnu::always_inline]] inline Lanes Load(const std::vector<double>& column,
                                         std::size_t o) {
  Lanes v;
  std::memcpy(&v, column.data() + o, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void Store(std::vector<double>& column, std::size_t o,
                                         Lanes v) {
  std::memcpy(column.data() + o, &v, sizeof v);
}
[[gnu::always_inline]] inline double LaneSum(Lanes v) {
  return (v[0] + v[1]) + (v[2] + v[3]);
}

// Rows of the normal matrix accumulated together over all positions, their partial
// sums held in registers (5 groups: 10 of the 16 SSE2 registers, 5 of AVX2's).
constexpr int kRowBlock = 5;

// See NormPositions::LinearizeRows.
[[gnu::always_inline]] inline void LinearizeRowsKernel(NormPositions::Arrays& a,
                                                       const CalibrationModel& model,
                                                       double K) {
  const Eigen::Matrix3d t = model.InverseJacobianObservation();  // T^-1, lower
  const double t00 = t(0, 0), t10 = t(1, 0), t11 = t(1, 1);
  const double t20 = t(2, 0), t21 = t(2, 1), t22 = t(2, 2);
  const Eigen::Vector3d b = model.bias();
  const double k_squared = K * K;
  for (std::size_t o = 0; o < a.padded; o += NormPositions::kLanes) {
    const Lanes L0 = Load(a.adjusted[0], o), L1 = Load(a.adjusted[1], o),
                L2 = Load(a.adjusted[2], o);
    const Lanes u0 = L0 - b[0], u1 = L1 - b[1], u2 = L2 - b[2];
    const Lanes x0 = t00 * u0;  // x = T^-1 (L - b)
    const Lanes x1 = t10 * u0 + t11 * u1;
    const Lanes x2 = t20 * u0 + t21 * u1 + t22 * u2;
    const Lanes B0 = 2.0 * (t00 * x0 + t10 * x1 + t20 * x2);  // B = 2 x^T T^-1
    const Lanes B1 = 2.0 * (t11 * x1 + t21 * x2);
    const Lanes B2 = 2.0 * (t22 * x2);
    const Lanes F = x0 * x0 + x1 * x1 + x2 * x2 - k_squared;  // (5)
    Store(a.row[kMisclosure], o,
          F + B0 * (Load(a.reading[0], o) - L0) + B1 * (Load(a.reading[1], o) - L1) +
              B2 * (Load(a.reading[2], o) - L2));  // (8)
    Store(a.weight, o,
          Load(a.real, o) / (Load(a.variance, o) * (B0 * B0 + B1 * B1 + B2 * B2)));  // 1/M
    Store(a.row[kSfX], o, -B0 * x0);  // A = dF/dxi = -B ForwardJacobian(x)
    Store(a.row[kSfY], o, -B1 * x1);
    Store(a.row[kSfZ], o, -B2 * x2);
    Store(a.row[kBiasX], o, -B0);
    Store(a.row[kBiasY], o, -B1);
    Store(a.row[kBiasZ], o, -B2);
    Store(a.row[kThetaYz], o, B1 * x0);
    Store(a.row[kThetaZy], o, -B2 * x0);
    Store(a.row[kThetaZx], o, B2 * x1);
  }
}

// sum_i weight_i row_j,i row_k,i over all positions for the Count rows k from
// `first`, as lane sums (Count a constant, so that the sums stay in registers).
template <int Count>
[[gnu::always_inline]] inline void AccumulateBlock(const NormPositions::Arrays& a, int j,
                                                   int first, double* out[]) {
  Lanes sums[Count] = {};
  for (std::size_t o = 0; o < a.padded; o += NormPositions::kLanes) {
    const Lanes wa = Load(a.weight, o) * Load(a.row[j], o);
    for (int k = 0; k < Count; ++k) sums[k] += wa * Load(a.row[first + k], o);
  }
  for (int k = 0; k < Count; ++k) *out[k] = LaneSum(sums[k]);
}

// See NormPositions::AccumulateRows.
[[gnu::always_inline]] inline void AccumulateRowsKernel(const NormPositions::Arrays& a,
                                                        ParamMatrix& normal,
                                                        ParamVector& rhs) {
  for (int j = 0; j < kNumParams; ++j) {
    for (int first = j; first < kRows; first += kRowBlock) {
      double* out[kRowBlock];
      const int count = std::min(kRowBlock, kRows - first);
      for (int k = 0; k < count; ++k) {
        const int i = first + k;
        out[k] = i == kMisclosure ? &rhs[j] : &normal(i, j);
      }
      switch (count) {
        case 5: AccumulateBlock<5>(a, j, first, out); break;
        case 4: AccumulateBlock<4>(a, j, first, out); break;
        case 3: AccumulateBlock<3>(a, j, first, out); break;
        case 2: AccumulateBlock<2>(a, j, first, out); break;
        default: AccumulateBlock<1>(a, j, first, out); break;
      }
    }
  }
}

// See NormPositions::Adjust.
[[gnu::always_inline]] inline void AdjustKernel(NormPositions::Arrays& a,
                                                const ParamVector& delta) {
  for (std::size_t o = 0; o < a.padded; o += NormPositions::kLanes) {
    Lanes a_delta = Load(a.row[0], o) * delta[0];
    for (int j = 1; j < kNumParams; ++j) a_delta += Load(a.row[j], o) * delta[j];
    const Lanes scale =
        Load(a.variance, o) * (Load(a.row[kMisclosure], o) + a_delta) * Load(a.weight, o);
    for (int axis = 0; axis < 3; ++axis) {  // A_b = -B
      Store(a.adjusted[axis], o,
            Load(a.reading[axis], o) + scale * Load(a.row[kBiasX + axis], o));  // (10)
    }
  }
}

struct Kernels {
  void (*linearize)(NormPositions::Arrays&, const CalibrationModel&, double);
  void (*accumulate)(const NormPositions::Arrays&, ParamMatrix&, ParamVector&);
  void (*adjust)(NormPositions::Arrays&, const ParamVector&);
};

constexpr Kernels kBaseline = {
    [](NormPositions::Arrays& a, const CalibrationModel& m, double K) {
      LinearizeRowsKernel(a, m, K);
    },
    [](const NormPositions::Arrays& a, ParamMatrix& n, ParamVector& r) {
      AccumulateRowsKernel(a, n, r);
    },
    [](NormPositions::Arrays& a, const ParamVector& d) { AdjustKernel(a, d); }};

#if MPCAL_NORM_POSITIONS_X86
[[gnu::target("avx2")]] void LinearizeAvx2(NormPositions::Arrays& a,
                                           const CalibrationModel& m, double K) {
  LinearizeRowsKernel(a, m, K);
}
[[gnu::target("avx2")]] void AccumulateAvx2(const NormPositions::Arrays& a,
                                            ParamMatrix& n, ParamVector& r) {
  AccumulateRowsKernel(a, n, r);
}
[[gnu::target("avx2")]] void AdjustAvx2(NormPositions::Arrays& a, const ParamVector& d) {
  AdjustKernel(a, d);
}
constexpr Kernels kAvx2 = {LinearizeAvx2, AccumulateAvx2, AdjustAvx2};
#endif

const Kernels& KernelsFor(bool avx2) {
#if MPCAL_NORM_POSITIONS_X86
  if (avx2) return kAvx2;
#endif
  (void)avx2;
  return kBaseline;
}

}  // namespace

bool NormPositions::CpuHasAvx2() {
#if MPCAL_NORM_POSITIONS_X86
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

NormPositions::NormPositions(bool avx2) : avx2_(avx2 && CpuHasAvx2()) {}

void NormPositions::Load(std::span<const StaticObservation> observations) {
  const std::size_t n = observations.size();
  a_.padded = (n + kLanes - 1) / kLanes * kLanes;
  const auto grow = [&](std::vector<double>& c) {
    if (c.size() < a_.padded) c.resize(a_.padded);
  };
  for (int axis = 0; axis < 3; ++axis) {
    grow(a_.reading[axis]);
    grow(a_.adjusted[axis]);
  }
  for (std::vector<double>& c : a_.row) grow(c);
  for (std::vector<double>* c : {&a_.variance, &a_.real, &a_.weight}) grow(*c);
  for (std::size_t p = 0; p < a_.padded; ++p) {
    const bool real = p < n;
    const StaticObservation& o = observations[real ? p : 0];
    for (int axis = 0; axis < 3; ++axis) {
      a_.reading[axis][p] = a_.adjusted[axis][p] = o.mean[axis];  // L_0 = l
    }
    a_.variance[p] = o.MeanVariance();
    a_.real[p] = real ? 1.0 : 0.0;
  }
}

void NormPositions::Linearize(const CalibrationModel& model, double K,
                              ParamMatrix& normal, ParamVector& rhs) {
  const Kernels& kernels = KernelsFor(avx2_);
  kernels.linearize(a_, model, K);
  kernels.accumulate(a_, normal, rhs);
}

void NormPositions::Adjust(const ParamVector& delta) { KernelsFor(avx2_).adjust(a_, delta); }

}  // namespace mpcal::estimators
