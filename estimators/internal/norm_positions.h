// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The positions of a Gauss-Helmert fit on the norm condition (5), laid out for the
// iteration's two passes over them (gauss_helmert.cc, Eqs. (7)-(10)): one array per
// quantity, the positions in groups of kLanes, so that each loop over a group runs
// its kLanes positions side by side in vector registers. A group's lanes are summed
// in a fixed order, so the result is the same on every instruction set.

#include <cstddef>
#include <span>
#include <vector>

#include "estimators/model/calibration_model.h"
#include "estimators/model/observation.h"

namespace mpcal::estimators {

class NormPositions {
 public:
  static constexpr int kLanes = 4;
  // Rows kept per position: the nine entries of A_i (the parameters' order), then w_i.
  static constexpr int kRows = kNumParams + 1;
  static constexpr int kMisclosure = kNumParams;

  // The AVX2 kernels when `avx2` and the CPU has them (CpuHasAvx2), else the
  // baseline ones; the two give the same bits (norm_positions.cc).
  explicit NormPositions(bool avx2 = true);
  static bool CpuHasAvx2();

  // Takes the readings l_i and variances v_i = sigma_i^2 / N_i, and sets the adjusted
  // observations L_i = l_i. Grows its arrays to the largest count seen and then keeps
  // them, so that a thread's fits do not allocate.
  void Load(std::span<const StaticObservation> observations);

  // The normal equations (9) of the linearisation at (model, L): the lower triangle
  // of N = sum_i A_i^T A_i / M_i and rhs = sum_i A_i^T w_i / M_i, with w_i of (8) and
  // M_i = v_i |B_i|^2; keeps A_i, w_i and 1 / M_i for Adjust.
  void Linearize(const CalibrationModel& model, double K, ParamMatrix& normal,
                 ParamVector& rhs);

  // L_i = l_i - v_i B_i^T (w_i + A_i delta) / M_i                            (10)
  void Adjust(const ParamVector& delta);

  // The same normal matrix at the truth, for the Cramer-Rao bound (crlb.h): takes
  // the true inputs x_i = K u_i and variances v_i, and Information gives
  // sum_i A_i^T A_i / M_i with A_i and B_i formed from x_i itself (no round trip
  // through a reading), so that a component zero in every x_i leaves an exactly zero
  // column. The same rows and sums as Linearize.
  void LoadInputs(std::span<const Eigen::Vector3d> inputs,
                  std::span<const double> variances);
  void Information(const CalibrationModel& truth, ParamMatrix& information);

  // One array per quantity, of the padded position count (a multiple of kLanes).
  // Padding lanes repeat the first position and have weight 0, so they add nothing
  // to the sums.
  struct Arrays {
    std::size_t padded = 0;
    std::vector<double> reading[3];   // l_i
    std::vector<double> adjusted[3];  // L_i (LoadInputs: x_i)
    std::vector<double> variance;     // v_i
    std::vector<double> real;         // 1 for a position, 0 for padding
    std::vector<double> row[kRows];   // A_i and w_i (8) at the last linearisation
    std::vector<double> weight;       // 1 / M_i, 0 for padding
  };

 private:
  // Pads the position count to whole groups and grows the arrays to it.
  void Resize(std::size_t n);

  bool avx2_;
  Arrays a_;
};

// One position's row of the normal matrix at the truth, with the same formula as
// NormPositions::Information: the information of the position is weight a^T a.
// t_inverse is T^-1 of the truth (CalibrationModel::InverseJacobianObservation),
// formed once by the caller.
struct NormRow {
  ParamRow a;
  double weight = 0.0;
};
NormRow NormRowAtInput(const Eigen::Matrix3d& t_inverse, const Eigen::Vector3d& x,
                       double variance);

}  // namespace mpcal::estimators
