// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/design/design_search.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include "estimators/internal/design_objective.h"

namespace mpcal::estimators {
namespace {

using design_internal::Cap;
using design_internal::Objective;
using design_internal::TermModel;
using design_internal::Uniform;

// Central-difference step of the tangent coordinates, cbrt(eps): the terms are O(1)
// smooth functions of u, so truncation (h^2) and rounding (eps / h) are ~1e-11.
const double kTangentStep = std::cbrt(std::numeric_limits<double>::epsilon());
constexpr double kFirstStep = 0.1;  // largest angle moved by the first step [rad]
constexpr double kMaxStep = 0.5;    // cap of that angle [rad]
constexpr double kMinStep = 1e-10;  // no decrease above it: a stationary set [rad]

// Start 0: the Fibonacci lattice of the cap, f_i = (i + 1/2)/N, azimuth
// i pi (3 - sqrt 5) [Gonzalez2010] (sim's fibonacci:N, cap:N:DEG). Later starts: N
// uniform random points of the cap.
std::vector<Eigen::Vector3d> StartSet(const Cap& cap, int count, int start,
                                      std::mt19937_64& engine) {
  std::vector<Eigen::Vector3d> u;
  for (int i = 0; i < count; ++i) {
    if (start == 0) {
      u.push_back(
          cap.At((i + 0.5) / count, i * std::numbers::pi * (3.0 - std::sqrt(5.0))));
    } else {
      const double f = Uniform(engine);
      u.push_back(cap.At(f, 2.0 * std::numbers::pi * Uniform(engine)));
    }
  }
  return u;
}

struct Run {
  std::vector<Eigen::Vector3d> directions;
  double phi = 0.0;
  int iterations = 0;
};

ParamMatrix SumOf(const std::vector<ParamMatrix>& terms) {
  ParamMatrix J = ParamMatrix::Zero();
  for (const ParamMatrix& t : terms) J += t;
  return J;
}

// The Riemannian gradient of phi w.r.t. u (a tangent vector): with (e1, e2) a basis
// of the tangent plane, dphi/de_k = <dphi/dJ, dJ_i/de_k> (chain rule; only u's term
// moves), dJ_i/de_k by central differences of J_i(normalize(u +- h e_k)).
Eigen::Vector3d TangentGradient(const Eigen::Vector3d& u, const ParamMatrix& G,
                                TermModel& term) {
  const Eigen::Vector3d e1 = u.unitOrthogonal();
  const Eigen::Vector3d e2 = u.cross(e1);
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& e : {e1, e2}) {
    const double d_inner = term.Inner((u + kTangentStep * e).normalized(), G) -
                           term.Inner((u - kTangentStep * e).normalized(), G);
    r += d_inner / (2.0 * kTangentStep) * e;
  }
  return r;
}

// One projected gradient step with backtracking: u_i <- P(normalize(u_i - a r_i /
// max_j |r_j|)), a the largest angle moved, halved until phi decreases. Returns
// false (run unchanged) when no a >= kMinStep decreases phi.
bool Step(Run& run, std::vector<ParamMatrix>& terms, double& step, const Cap& cap,
          const Objective& objective, TermModel& term) {
  const ParamMatrix G = objective.Gradient(SumOf(terms));
  std::vector<Eigen::Vector3d> r;
  double r_max = 0.0;
  for (const Eigen::Vector3d& u : run.directions) {
    r.push_back(cap.Feasible(u, TangentGradient(u, G, term)));
    r_max = std::max(r_max, r.back().norm());
  }
  for (; r_max > 0.0 && step >= kMinStep; step *= 0.5) {
    std::vector<Eigen::Vector3d> trial = run.directions;
    std::vector<ParamMatrix> trial_terms = terms;
    for (std::size_t i = 0; i < trial.size(); ++i) {
      trial[i] = cap.Project((trial[i] - step / r_max * r[i]).normalized());
      trial_terms[i] = term(trial[i]);
    }
    const double phi = objective.Value(SumOf(trial_terms));
    if (phi < run.phi) {
      run = {std::move(trial), phi, run.iterations};
      terms = std::move(trial_terms);
      return true;
    }
  }
  return false;
}

Run Descend(std::vector<Eigen::Vector3d> start, const Cap& cap,
            const Objective& objective, TermModel& term,
            const DesignSearchOptions& options) {
  std::vector<ParamMatrix> terms;
  for (const Eigen::Vector3d& u : start) terms.push_back(term(u));
  Run run{std::move(start), objective.Value(SumOf(terms)), 0};
  double step = kFirstStep;
  while (run.iterations < options.max_iterations) {
    const double before = run.phi;
    if (!Step(run, terms, step, cap, objective, term)) break;
    ++run.iterations;
    step = std::min(2.0 * step, kMaxStep);
    // phi is a logarithm: its decrease is the relative improvement of A (or det).
    if (before - run.phi < options.tolerance) break;
  }
  return run;
}

}  // namespace

DesignSearchResult OptimizeDesign(const DesignProblem& problem,
                                  const DesignSearchOptions& options) {
  design_internal::Validate(problem, options);
  TermModel term(problem);
  const Cap cap(problem.max_tilt_deg);
  std::mt19937_64 engine(options.seed);
  // The ridge, from the lattice start (which draws nothing), is fixed for every start.
  ParamMatrix lattice_information = ParamMatrix::Zero();
  for (const Eigen::Vector3d& u : StartSet(cap, problem.count, 0, engine)) {
    lattice_information += term(u);
  }
  const Objective objective(problem.criterion,
                            design_internal::RidgeOf(lattice_information));
  Run best;
  int best_start = 0, iterations = 0;
  for (int start = 0; start < options.starts; ++start) {
    std::vector<Eigen::Vector3d> u = StartSet(cap, problem.count, start, engine);
    Run run = Descend(std::move(u), cap, objective, term, options);
    iterations += run.iterations;
    if (start == 0 || run.phi < best.phi) {
      best = std::move(run);
      best_start = start;
    }
  }
  return design_internal::Finish(problem, std::move(best.directions), best_start,
                                 iterations, objective.evaluations());
}

}  // namespace mpcal::estimators
