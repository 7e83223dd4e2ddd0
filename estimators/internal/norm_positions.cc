// SPDX-License-Identifier: BSD-3-Clause
// The two passes of the Gauss-Helmert iteration over the positions (gauss_helmert.cc
// states the equations), a group of kLanes positions at a time.
//
// A group is one GCC vector of four doubles (Lanes): every operation on it is
// element by element, and nothing sums across lanes before LaneSum, so the bits do
// not depend on how the compiler maps it to registers. The kernels are compiled
// twice, for the x86-64 baseline (two SSE2 registers per group) and for AVX2 (one
// register), and the best the CPU has is chosen at run time; the file is built
// without FMA contraction (estimators/CMakeLists.txt), so both give the same bits.
#include "estimators/internal/norm_positions.h"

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

// The rows of the norm condition at x = T^-1 (L - b): B = 2 x^T T^-1,
// A = dF/dxi = -B ForwardJacobian(x) (calibration_model.h) and the weight
// 1 / M = real / (v |B|^2). V is Lanes (a group of positions) or double (one): the
// one formula for the solver's passes, the bound and the design search.
template <typename V>
struct Rows {
  V a[kNumParams];
  V weight;
};
template <typename V>
[[gnu::always_inline]] inline Rows<V> RowsAt(const Eigen::Matrix3d& t, V x0, V x1, V x2,
                                             V variance, V real) {
  const V B0 = 2.0 * (t(0, 0) * x0 + t(1, 0) * x1 + t(2, 0) * x2);
  const V B1 = 2.0 * (t(1, 1) * x1 + t(2, 1) * x2);
  const V B2 = 2.0 * (t(2, 2) * x2);
  return {{-B0 * x0, -B1 * x1, -B2 * x2, -B0, -B1, -B2, B1 * x0, -B2 * x0, B2 * x1},
          real / (variance * (B0 * B0 + B1 * B1 + B2 * B2))};
}
static_assert(kSfX == 0 && kSfY == 1 && kSfZ == 2 && kBiasX == 3 && kBiasY == 4 &&
                  kBiasZ == 5 && kThetaYz == 6 && kThetaZy == 7 && kThetaZx == 8,
              "RowsAt lists A in the order of xi");

// Stores the rows of group o and its misclosures w.
[[gnu::always_inline]] inline void StoreRows(NormPositions::Arrays& a, std::size_t o,
                                             const Rows<Lanes>& r, Lanes w) {
  for (int j = 0; j < kNumParams; ++j) Store(a.row[j], o, r.a[j]);
  Store(a.row[kMisclosure], o, w);
  Store(a.weight, o, r.weight);
}

// See NormPositions::Linearize: the rows at (model, L).
[[gnu::always_inline]] inline void LinearizeRowsKernel(NormPositions::Arrays& a,
                                                       const CalibrationModel& model,
                                                       double K) {
  const Eigen::Matrix3d t = model.InverseJacobianObservation();  // T^-1, lower
  const Eigen::Vector3d b = model.bias();
  const double k_squared = K * K;
  for (std::size_t o = 0; o < a.padded; o += NormPositions::kLanes) {
    const Lanes L0 = Load(a.adjusted[0], o), L1 = Load(a.adjusted[1], o),
                L2 = Load(a.adjusted[2], o);
    const Lanes u0 = L0 - b[0], u1 = L1 - b[1], u2 = L2 - b[2];
    const Lanes x0 = t(0, 0) * u0;  // x = T^-1 (L - b)
    const Lanes x1 = t(1, 0) * u0 + t(1, 1) * u1;
    const Lanes x2 = t(2, 0) * u0 + t(2, 1) * u1 + t(2, 2) * u2;
    const Rows<Lanes> r = RowsAt(t, x0, x1, x2, Load(a.variance, o), Load(a.real, o));
    const Lanes F = x0 * x0 + x1 * x1 + x2 * x2 - k_squared;  // (5)
    // w = F + B (l - L) (8), with B = -A_b
    const Lanes w = F - r.a[kBiasX] * (Load(a.reading[0], o) - L0) -
                    r.a[kBiasY] * (Load(a.reading[1], o) - L1) -
                    r.a[kBiasZ] * (Load(a.reading[2], o) - L2);
    StoreRows(a, o, r, w);
  }
}

// See NormPositions::Information: the rows at the truth, from x itself, w = 0.
[[gnu::always_inline]] inline void InputRowsKernel(NormPositions::Arrays& a,
                                                   const CalibrationModel& truth) {
  const Eigen::Matrix3d t = truth.InverseJacobianObservation();
  for (std::size_t o = 0; o < a.padded; o += NormPositions::kLanes) {
    StoreRows(a, o,
              RowsAt(t, Load(a.adjusted[0], o), Load(a.adjusted[1], o),
                     Load(a.adjusted[2], o), Load(a.variance, o), Load(a.real, o)),
              Lanes{});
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

// The sums of NormPositions::Linearize and Information: the lower triangle of
// sum_i weight_i r_i r_i^T over the rows r = (A, w), with rhs in its last row.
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
        case 5:
          AccumulateBlock<5>(a, j, first, out);
          break;
        case 4:
          AccumulateBlock<4>(a, j, first, out);
          break;
        case 3:
          AccumulateBlock<3>(a, j, first, out);
          break;
        case 2:
          AccumulateBlock<2>(a, j, first, out);
          break;
        default:
          AccumulateBlock<1>(a, j, first, out);
          break;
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
  void (*input_rows)(NormPositions::Arrays&, const CalibrationModel&);
  void (*accumulate)(const NormPositions::Arrays&, ParamMatrix&, ParamVector&);
  void (*adjust)(NormPositions::Arrays&, const ParamVector&);
};

constexpr Kernels kBaseline = {
    [](NormPositions::Arrays& a, const CalibrationModel& m, double K) {
      LinearizeRowsKernel(a, m, K);
    },
    [](NormPositions::Arrays& a, const CalibrationModel& m) { InputRowsKernel(a, m); },
    [](const NormPositions::Arrays& a, ParamMatrix& n, ParamVector& r) {
      AccumulateRowsKernel(a, n, r);
    },
    [](NormPositions::Arrays& a, const ParamVector& d) { AdjustKernel(a, d); }};

#if MPCAL_NORM_POSITIONS_X86
[[gnu::target("avx2")]] void LinearizeAvx2(NormPositions::Arrays& a,
                                           const CalibrationModel& m, double K) {
  LinearizeRowsKernel(a, m, K);
}
[[gnu::target("avx2")]] void InputRowsAvx2(NormPositions::Arrays& a,
                                           const CalibrationModel& m) {
  InputRowsKernel(a, m);
}
[[gnu::target("avx2")]] void AccumulateAvx2(const NormPositions::Arrays& a,
                                            ParamMatrix& n, ParamVector& r) {
  AccumulateRowsKernel(a, n, r);
}
[[gnu::target("avx2")]] void AdjustAvx2(NormPositions::Arrays& a, const ParamVector& d) {
  AdjustKernel(a, d);
}
constexpr Kernels kAvx2 = {LinearizeAvx2, InputRowsAvx2, AccumulateAvx2, AdjustAvx2};
#endif

const Kernels& KernelsFor(bool avx2) {
#if MPCAL_NORM_POSITIONS_X86
  if (avx2) return kAvx2;
#endif
  (void)avx2;
  return kBaseline;
}

}  // namespace

NormRow NormRowAtInput(const Eigen::Matrix3d& t_inverse, const Eigen::Vector3d& x,
                       double variance) {
  const Rows<double> r = RowsAt(t_inverse, x[0], x[1], x[2], variance, 1.0);
  NormRow row;
  for (int j = 0; j < kNumParams; ++j) row.a[j] = r.a[j];
  row.weight = r.weight;
  return row;
}

bool NormPositions::CpuHasAvx2() {
#if MPCAL_NORM_POSITIONS_X86
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

NormPositions::NormPositions(bool avx2) : avx2_(avx2 && CpuHasAvx2()) {}

void NormPositions::Resize(std::size_t n) {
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
}

void NormPositions::Load(std::span<const StaticObservation> observations) {
  const std::size_t n = observations.size();
  Resize(n);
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

void NormPositions::LoadInputs(std::span<const Eigen::Vector3d> inputs,
                               std::span<const double> variances) {
  const std::size_t n = inputs.size();
  Resize(n);
  for (std::size_t p = 0; p < a_.padded; ++p) {
    const bool real = p < n;
    const std::size_t i = real ? p : 0;
    for (int axis = 0; axis < 3; ++axis) a_.adjusted[axis][p] = inputs[i][axis];
    a_.variance[p] = variances[i];
    a_.real[p] = real ? 1.0 : 0.0;
  }
}

void NormPositions::Information(const CalibrationModel& truth, ParamMatrix& information) {
  const Kernels& kernels = KernelsFor(avx2_);
  kernels.input_rows(a_, truth);
  ParamVector unused;
  kernels.accumulate(a_, information, unused);
  information.triangularView<Eigen::StrictlyUpper>() = information.transpose();
}

void NormPositions::Linearize(const CalibrationModel& model, double K,
                              ParamMatrix& normal, ParamVector& rhs) {
  const Kernels& kernels = KernelsFor(avx2_);
  kernels.linearize(a_, model, K);
  kernels.accumulate(a_, normal, rhs);
}

void NormPositions::Adjust(const ParamVector& delta) {
  KernelsFor(avx2_).adjust(a_, delta);
}

}  // namespace mpcal::estimators
