// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// How informative a set of positions is for a method: rank and unobservable
// parameters, the per-parameter Cramer-Rao bound, and the classical optimal-design
// criteria of the Fisher information [Pukelsheim2006, Ch. 6].
//
// Scaling. SF [1], b [sensor units] and th [rad] have different units, so J itself
// has no meaningful trace or eigenvalues. The criteria use the information of the
// dimensionless parameters xi_j / c_j,
//
//   J_s = C J C,   C = diag(c_1 .. c_9)                            [Kay1993, Sec. 3.8]
//
// with reference magnitudes c_j. The default (DefaultParameterScales) is c = 1e-3 for
// SF, 1e-3 K for b and 1e-3 rad for th: each is the parameter error that moves a
// reading by 1e-3 K at a full-scale input K, so one unit of every scaled parameter
// has the same effect on the data. Then J_s = (1e-3 K / s)^2 M, s^2 = sigma^2 / N,
// with M dimensionless (a function of the directions and of xi only): the criteria
// do not depend on the unit system, and the ranking of designs not on K, sigma or N.
// With a count N_i per position (Design::samples) M weighs position i by N_i / N for
// any reference N: the ranking depends on the ratios of the counts, not on their
// common scale. (The design search, estimators/design/design_search.h, scores sets of
// positions that share one samples_per_position.)
// diag(J_s^-1) holds (CRLB_j / c_j)^2, so sqrt(A) is the RMS over the parameters of
// the bound in units of 1e-3 (SF), 1e-3 K (b) and 1 mrad (th). Rejected: scaling by a
// reference design's bound (the criteria would depend on that choice) and the
// correlation scaling diag(J)^-1/2 (it depends on the design being scored). The
// ranking by D does not depend on C (det(C J C) = det(C)^2 det J); A and E do.
//
// Criteria, on the p parameters the method estimates (SPM: p = 6, th is known),
// lambda_k the eigenvalues of J_s restricted to them [Pukelsheim2006, Ch. 6]:
//
//   D = det(J_s)^(1/p) = exp(mean_k ln lambda_k)     larger is better
//   A = trace(J_s^-1) / p = mean_k 1 / lambda_k      smaller is better
//   E = lambda_min                                  larger is better
//   condition number = lambda_max / lambda_min       (of J_s)
//
// They exist only when the design identifies all p parameters (rank p); otherwise
// the scores say "not identifiable" (no criteria), never a NaN or an inf, and still
// give the rank and the unobservable parameters. Rank and observability are
// ComputeCrlb's: decided at the truth, where the criteria and the bound are too.

#include <bitset>
#include <optional>
#include <string_view>
#include <vector>

#include "estimators/bound/crlb.h"
#include "estimators/model/calibration_model.h"
#include "estimators/solvers/method.h"

namespace mpcal::estimators {

// c = [1e-3 (SF) x3, 1e-3 K (b) x3, 1e-3 rad (th) x3]. Throws std::invalid_argument
// unless K is finite and > 0.
ParamVector DefaultParameterScales(double K);

struct DesignScoreOptions {
  // Reference magnitudes c_j [unit of parameter j], each finite and > 0;
  // absent: DefaultParameterScales(design.K).
  std::optional<ParamVector> parameter_scales;
};

// The scales `options` resolve to for reference magnitude K: its parameter_scales,
// or DefaultParameterScales(K). Throws std::invalid_argument naming the entry unless
// each is finite and > 0.
ParamVector ResolveParameterScales(const DesignScoreOptions& options, double K);

struct DesignCriteria {
  double d = 0.0;                 // det(J_s)^(1/p)           [1]
  double log_det = 0.0;           // ln det(J_s) = p ln D     [1]
  double a = 0.0;                 // trace(J_s^-1) / p        [1]
  double e = 0.0;                 // lambda_min(J_s)          [1]
  double condition_number = 0.0;  // lambda_max / lambda_min of J_s
};

struct DesignScores {
  int rank = 0;                                // of J of the estimated, at the truth
  std::bitset<kNumParams> estimated;           // parameters the method estimates
  std::bitset<kNumParams> observable;          // estimated and estimable at the truth
  std::vector<std::string_view> unobservable;  // ParamName of estimated & !observable
  ParamVector crlb_std = ParamVector::Zero();  // ComputeCrlb's std [SI]; 0: none
  ParamVector parameter_scales = ParamVector::Zero();  // c used
  ParamMatrix scaled_fisher = ParamMatrix::Zero();     // J_s (0 outside estimated)
  std::optional<DesignCriteria> criteria;  // present iff rank == estimated.count() > 0

  bool identifiable() const { return criteria.has_value(); }
};

// The scores of `method` with `design` at `truth` (CalibrationModel() for the ideal
// sensor). Preconditions: those of ComputeCrlb, and valid parameter scales
// (std::invalid_argument naming the field otherwise).
DesignScores ScoreDesign(Method method, const CalibrationModel& truth,
                         const Design& design, const DesignScoreOptions& options = {});
// The same from a bound already computed (a method without a Design: the
// gyroscope by integration), K the reference of the parameter scales.
DesignScores ScoreBound(const Crlb& crlb, double K,
                        const DesignScoreOptions& options = {});

}  // namespace mpcal::estimators
