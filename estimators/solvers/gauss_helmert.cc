// SPDX-License-Identifier: BSD-3-Clause
// MPM / MMPM: the Gauss-Helmert (implicit) least squares of [Paper, Eqs. (7)-(10)]
// on the norm condition F(l, xi) = |T^-1 (l - b)|^2 - K^2 = 0 of Eq. (5).
//
// At iteration k, with parameters xi_k and adjusted observations L_i (L_i = l_i at
// the start), each position i gives one scalar condition, linearised as
//   A_i Delta + B_i delta_i + w_i = 0                                      (7)
//   w_i = F(L_i, xi_k) + B_i (l_i - L_i)                                   (8)
// With G^-1 = Sigma_i = v_i I (v_i = sigma_i^2 / N_i), B G^-1 B^T is diagonal,
// M_i = v_i |B_i|^2, so that
//   Delta = -(sum A_i^T A_i / M_i)^-1 sum A_i^T w_i / M_i                  (9)
//   delta_i = -v_i B_i^T (w_i + A_i Delta) / M_i                           (10)
//   xi_{k+1} = xi_k + Delta,   L_i <- l_i + delta_i.
// The covariance of xi is (A^T (B G^-1 B^T)^-1 A)^-1 at the last linearisation.
#include "estimators/solvers/gauss_helmert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/internal/correlated_norm_positions.h"
#include "estimators/internal/norm_positions.h"
#include "estimators/internal/normal_equations.h"
#include "estimators/internal/observation_checks.h"
#include "estimators/solvers/sphere_fit.h"

namespace mpcal::estimators {
namespace {

// A reading is taken as a face (+-e_axis) for the starting point when it lies
// within this angle of the axis; sensor errors are far smaller than this.
constexpr double kFaceCosine = 0.96;  // cos(~16 deg)

// The six faces +x, -x, +y, -y, +z, -z: for each, the observation whose reading
// points along it with the largest cosine above kFaceCosine, compared as squares (no
// sqrt or division), if any. One pass over the readings.
using Faces = std::array<std::optional<std::size_t>, 6>;
Faces FindFacesByReading(std::span<const StaticObservation> obs) {
  Faces faces;
  std::array<double, 6> best_cos2;
  best_cos2.fill(kFaceCosine * kFaceCosine);
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double norm2 = obs[i].mean.squaredNorm();
    for (int axis = 0; axis < 3; ++axis) {
      const double along = obs[i].mean[axis];
      const int f = 2 * axis + (along < 0.0 ? 1 : 0);
      if (along == 0.0 || along * along <= best_cos2[f] * norm2) continue;
      best_cos2[f] = along * along / norm2;
      faces[f] = i;
    }
  }
  return faces;
}

// The bias of the sphere that best fits the readings with T = I (estimators/
// sphere_fit.h, |l_i - b| = R). For a symmetric set this is about the mean reading;
// for a set bunched on one side (a cap, a hemisphere) the mean is far off (~0.9 K
// for a 45 deg cap) and the iteration would diverge from it. Falls back to the mean
// when the readings do not determine a sphere (e.g. all in one plane).
Eigen::Vector3d SphereFitBias(std::span<const StaticObservation> obs) {
  SphereFit fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const StaticObservation& o : obs) {
    fit.Add(o.mean);
    mean += o.mean;
  }
  mean /= static_cast<double>(obs.size());
  const SphereFit::Sphere sphere = fit.Solve();
  return sphere.determined ? sphere.center : mean;
}

// The angles from the cross-axis readings of the faces: by Eq. (4), the faces +-K e_x
// read l_y = -+th_yz K + b_y and l_z = +-th_zy K + b_z, and +-K e_y read
// l_z = -+th_zx K + b_z, so half the difference of each pair over K is an angle.
void AnglesFromFaces(std::span<const StaticObservation> obs,
                     const std::array<std::size_t, 6>& face, double K, ParamVector& xi) {
  const auto half_difference = [&](int axis, int component) {
    return (obs[face[2 * axis]].mean[component] -
            obs[face[2 * axis + 1]].mean[component]) /
           (2.0 * K);
  };
  xi[kThetaYz] = -half_difference(0, 1);
  xi[kThetaZy] = half_difference(0, 2);
  xi[kThetaZx] = -half_difference(1, 2);
}

// Iteration zero: with the six faces among the readings (found by the readings,
// since MPM does not know the directions), the SPM formulas [Paper] for SF and b and
// the faces' cross-axis readings for th (AnglesFromFaces), so that the start is exact
// without noise and within the noise of six positions otherwise; the paper starts
// with th = 0, an error of the size of th, which costs one more iteration. Without
// the faces, T = I and b from the sphere fit (the paper's mean reading fails for
// one-sided sets, see SphereFitBias).
CalibrationModel InitialModel(std::span<const StaticObservation> obs, double K) {
  ParamVector xi = ParamVector::Zero();
  const Faces found = FindFacesByReading(obs);
  std::array<std::size_t, 6> face{};
  for (int f = 0; f < 6; ++f) {
    if (!found[f]) {
      xi.segment<3>(kBiasX) = SphereFitBias(obs);
      return CalibrationModel(xi);
    }
    face[f] = *found[f];
  }
  for (int axis = 0; axis < 3; ++axis) {
    const double lp = obs[face[2 * axis]].mean[axis],
                 lm = obs[face[2 * axis + 1]].mean[axis];
    xi[kBiasX + axis] = 0.5 * (lp + lm);
    xi[kSfX + axis] = (lp - lm) / (2.0 * K) - 1.0;
  }
  AnglesFromFaces(obs, face, K, xi);
  return CalibrationModel(xi);
}

// max_j |Delta_j| / scale_j: SF and th are dimensionless, biases scale with K.
double ScaledStep(const ParamVector& delta, double K) {
  double step = 0.0;
  for (int j = 0; j < kNumParams; ++j) {
    const bool is_bias = j >= kBiasX && j <= kBiasZ;
    step = std::max(step, std::abs(delta[j]) / (is_bias ? K : 1.0));
  }
  return step;
}

// Whether the iteration has converged after a scaled step of `step`, the one before
// it `previous` (infinite at the first). The iteration converges linearly, at a rate
// of the order of the noise relative to K (Table 1: ~5e-5, steps 9e-4, 7e-7, 3e-11),
// so the error left after the step is about step rho / (1 - rho) with the rate
// rho = step / previous, the standard a-posteriori estimate of a contraction; the
// test takes the step itself or that estimate, which spares the confirming
// iteration whose step only shows the tolerance met.
bool Converged(double step, double previous, double tolerance) {
  if (step <= tolerance) return true;
  return std::isfinite(previous) && step < previous &&
         step * step / (previous - step) <= tolerance;
}

// Outside the model's domain (CalibrationModel::Admits) or beyond the small-error
// limit of the options.
bool OutsideModel(const ParamVector& xi, double limit) {
  if (!CalibrationModel::Admits(xi)) return true;
  for (int j : {kSfX, kSfY, kSfZ, kThetaYz, kThetaZy, kThetaZx}) {
    if (std::abs(xi[j]) > limit) return true;
  }
  return false;
}

// A stationary point the positions do not determine: the first scale factor or angle
// whose standard deviation at the solution (sqrt of the diagonal of N^-1, at the
// per-sample sigma of the observations) exceeds a fifth of the small-error limit,
// i.e. whose 5-sigma interval is wider than the model's domain [-limit, limit]. A
// design the bound calls not identifiable reaches such points: noise makes its normal
// matrix numerically regular at the iterate (the rank test passes), and the step
// then vanishes where the data say nothing about the parameter (on the six faces
// listed twice, "converged" fits had standard deviations of 0.3-1.7 rad for the
// angles and errors of thousands of bound sigmas in SF). Cube26 at [Paper, Table 1]
// noise has 5e-5.
std::optional<int> UndeterminedParameter(const ParamMatrix& covariance, double limit) {
  for (int j : {kSfX, kSfY, kSfZ, kThetaYz, kThetaZy, kThetaZx}) {
    if (!(5.0 * std::sqrt(covariance(j, j)) <= limit)) return j;
  }
  return std::nullopt;
}

[[noreturn]] void RejectOption(const char* field, double value, const char* constraint) {
  throw std::invalid_argument(std::string("GaussHelmertOptions.") + field + " = " +
                              NumberText(value) + " must be " + constraint);
}

}  // namespace

void ValidateGaussHelmertOptions(const GaussHelmertOptions& o) {
  if (o.max_iterations < 1) RejectOption("max_iterations", o.max_iterations, ">= 1");
  if (!std::isfinite(o.step_tolerance) || !(o.step_tolerance > 0.0)) {
    RejectOption("step_tolerance", o.step_tolerance, "finite and > 0");
  }
  if (!std::isfinite(o.max_abs_scale_or_angle) || !(o.max_abs_scale_or_angle > 0.0)) {
    RejectOption("max_abs_scale_or_angle", o.max_abs_scale_or_angle, "finite and > 0");
  }
  if (o.covariance != CovarianceOutput::kFull &&
      o.covariance != CovarianceOutput::kVariances) {
    throw std::invalid_argument("GaussHelmertOptions.covariance = " +
                                std::to_string(static_cast<int>(o.covariance)) +
                                " must be kFull or kVariances");
  }
}

namespace {

// The positions' two passes, diagonal (NormPositions) or full (Correlated-
// NormPositions) weight; false: the weight matrix M is not positive definite.
bool LinearizeAt(NormPositions& p, const CalibrationModel& model, double K,
                 ParamMatrix& normal, ParamVector& rhs) {
  p.Linearize(model, K, normal, rhs);
  return true;
}
bool LinearizeAt(CorrelatedNormPositions& p, const CalibrationModel& model, double K,
                 ParamMatrix& normal, ParamVector& rhs) {
  return p.Linearize(model, K, normal, rhs);
}

Estimate SingularDesign(const ParamVector& xi) {
  Estimate e;
  e.estimated.set();
  e.xi = xi;
  e.status = Status::kSingularDesign;
  e.message =
      "MPM: the positions do not determine all nine parameters "
      "(too few independent directions)";
  return e;
}

// The fit left the model at iteration k.
void Diverged(int k, double limit, Estimate& e) {
  std::ostringstream m;
  m << "MPM diverged at iteration " << k << ": a scale factor or angle left [-"
    << NumberText(limit) << ", " << NumberText(limit)
    << "] or an iterate left the model's domain (1 + SF > 0, finite)";
  e.status = Status::kDiverged;
  e.message = m.str();
}

// The fit converged: its covariance N^-1 (or its diagonal, as asked), and kConverged
// unless the solution leaves a scale factor or angle undetermined
// (UndeterminedParameter, which reads the diagonal only).
void Finish(const NormalSolution& n, const GaussHelmertOptions& options, Estimate& e) {
  if (options.covariance == CovarianceOutput::kFull) {
    e.covariance = n.Inverse();
  } else {
    e.covariance.diagonal() = n.Variances();  // the rest stays 0
  }
  const double limit = options.max_abs_scale_or_angle;
  const std::optional<int> undetermined = UndeterminedParameter(e.covariance, limit);
  if (!undetermined) {
    e.status = Status::kConverged;
    return;
  }
  std::ostringstream m;
  m << "MPM: the step vanished at a point the positions do not determine: the "
       "fit's own standard deviation of "
    << ParamName(*undetermined) << " is "
    << NumberText(std::sqrt(e.covariance(*undetermined, *undetermined)))
    << ", more than a fifth of the model's domain [-" << NumberText(limit) << ", "
    << NumberText(limit) << "] (the design is nearly not identifiable)";
  e.status = Status::kSingularDesign;
  e.message = m.str();
}

// The iteration (7)-(10) from InitialModel on loaded positions.
template <typename Positions>
Estimate Iterate(std::span<const StaticObservation> observations, double K,
                 const GaussHelmertOptions& options, Positions& positions) {
  CalibrationModel model = InitialModel(observations, K);
  ParamMatrix normal;
  ParamVector rhs;
  Estimate e;
  e.estimated.set();
  double previous_step = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= options.max_iterations; ++k) {
    if (!LinearizeAt(positions, model, K, normal, rhs)) return SingularDesign(model.xi());
    const NormalSolution n = SolveNormalEquations(normal, rhs);
    if (n.singular) return SingularDesign(model.xi());
    const ParamVector delta = -n.solution;  // (9)
    positions.Adjust(delta);                // (10)
    e.xi = model.xi() + delta;  // the last iterate, kept for diagnosis if it fails
    e.iterations = k;
    e.final_correction = ScaledStep(delta, K);
    if (OutsideModel(e.xi, options.max_abs_scale_or_angle)) {
      Diverged(k, options.max_abs_scale_or_angle, e);
      return e;
    }
    model = CalibrationModel(e.xi);
    if (Converged(e.final_correction, previous_step, options.step_tolerance)) {
      Finish(n, options, e);
      return e;
    }
    previous_step = e.final_correction;
  }
  std::ostringstream m;
  m << "MPM did not converge in " << options.max_iterations
    << (options.max_iterations == 1 ? " iteration" : " iterations")
    << " (last scaled step " << NumberText(e.final_correction) << ")";
  e.status = Status::kMaxIterations;
  e.message = m.str();
  return e;
}

}  // namespace

Estimate SolveGaussHelmertNorm(std::span<const StaticObservation> observations, double K,
                               const GaussHelmertOptions& options) {
  ValidateGaussHelmertOptions(options);
  if (auto bad = CheckObservations(
          observations, K,
          {.min_positions = kNormFitMinPositions, .need_directions = false})) {
    return *bad;
  }
  thread_local NormPositions positions;  // grown once per thread: no allocation per fit
  positions.Load(observations);          // L_0 = l
  return Iterate(observations, K, options, positions);
}

Estimate SolveGaussHelmertNorm(std::span<const StaticObservation> observations, double K,
                               const PositionCovariance& covariance,
                               const GaussHelmertOptions& options) {
  ValidateGaussHelmertOptions(options);
  if (auto bad = CheckObservations(
          observations, K,
          {.min_positions = kNormFitMinPositions, .need_directions = false})) {
    return *bad;
  }
  thread_local CorrelatedNormPositions positions;  // sized once per thread and design
  positions.Load(observations, covariance);        // L_0 = l
  return Iterate(observations, K, options, positions);
}

std::optional<double> FullWeightVarianceFactor(
    std::span<const StaticObservation> observations, double K,
    const PositionCovariance& covariance, const ParamVector& xi) {
  const auto n = static_cast<int>(observations.size());
  CorrelatedNormPositions positions;
  positions.Load(observations, covariance);  // L = l
  ParamMatrix normal;
  ParamVector rhs;
  if (n <= kNumParams || !positions.Linearize(CalibrationModel(xi), K, normal, rhs)) {
    return std::nullopt;
  }
  return positions.WeightedMisclosure() / (n - kNumParams);
}

}  // namespace mpcal::estimators
