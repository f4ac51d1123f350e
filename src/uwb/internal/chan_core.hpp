#pragma once

// Chan's closed forms on a reference-form Problem<D> (every pair is (ref, i)).
// Coordinates are taken relative to the reference anchor s1: u = p − s1,
// t_i = s_i − s1. Squaring R_i = R1 + r_i gives the linear relation
//   t_iᵀ u + r_i R1 = b_i,   b_i = ½ (|t_i|² + h_i − h1 − r_i²)
// (eq. (17) with K_i = |s_i|² + h_i, ERRATA 16), plus R1² = |u|² + h1.

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "problem.hpp"

namespace rail_planner::uwb::internal {

/// D measurement indices (a non-deduced parameter type: D comes from the Problem).
template <int D>
struct SubsetOf {
  using type = std::array<Eigen::Index, static_cast<std::size_t>(D)>;
};
template <int D>
using Subset = typename SubsetOf<D>::type;

template <int D>
struct Stage1 {
  bool valid = false;
  Eigen::Matrix<double, D, 1> offset = Eigen::Matrix<double, D, 1>::Zero();  ///< u
  double r1 = 0.0;
  /// G̃ᵀ G̃ = Cov(φ)⁻¹ of φ = [u; R1] with the final weights.
  Eigen::Matrix<double, D + 1, D + 1> information = Eigen::Matrix<double, D + 1, D + 1>::Zero();
};

/// Chan–Ho stage 1: WLS on φ = [u; R1], weights (B Q B)⁻¹, B = I first, then
/// B = diag(R_i) from the previous solution, `reweights` times. Needs m ≥ D + 1.
template <int D>
Stage1<D> chanStage1(const Problem<D>& problem, int reweights) {
  using Row = Eigen::Matrix<double, Eigen::Dynamic, D + 1>;
  Stage1<D> out;
  const Eigen::Index m = problem.size();
  if (m < D + 1) return out;
  const int ref = problem.pairs.front().a;
  const Eigen::Matrix<double, D, 1> s1 = problem.anchors.col(ref);
  const double h1 = problem.offset_sq[ref];
  Row g(m, D + 1);
  Eigen::VectorXd b(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const int i = problem.pairs[k].b;
    const Eigen::Matrix<double, D, 1> t = problem.anchors.col(i) - s1;
    g.row(k).template head<D>() = t.transpose();
    g(k, D) = problem.r[k];
    b[k] = 0.5 * (t.squaredNorm() + problem.offset_sq[i] - h1 - problem.r[k] * problem.r[k]);
  }
  Eigen::VectorXd range_b = Eigen::VectorXd::Ones(m);
  const auto lower = problem.q_lower.template triangularView<Eigen::Lower>();
  for (int pass = 0; pass <= reweights; ++pass) {
    Row gw = range_b.cwiseInverse().asDiagonal() * g;
    Eigen::VectorXd bw = b.cwiseQuotient(range_b);
    lower.solveInPlace(gw);
    lower.solveInPlace(bw);
    out.information = gw.transpose() * gw;
    const Eigen::LDLT<Eigen::Matrix<double, D + 1, D + 1>> ldlt(out.information);
    // Exactly singular where all r_i vanish (the tag at the anchors' circumcentre).
    if (!isRegular(ldlt)) {
      out.valid = false;
      return out;
    }
    const Eigen::Matrix<double, D + 1, 1> phi = ldlt.solve(gw.transpose() * bw);
    if (!phi.allFinite()) {
      out.valid = false;
      return out;
    }
    out.offset = phi.template head<D>();
    out.r1 = phi[D];
    out.valid = true;
    if (pass < reweights) {
      const Eigen::Matrix<double, D, 1> p = s1 + out.offset;
      for (Eigen::Index k = 0; k < m; ++k) {
        range_b[k] = std::max(problem.range(problem.pairs[k].b, p), 1e-6 * problem.scale);
      }
    }
  }
  return out;
}

/// Chan–Ho stage 2: WLS on the squared offsets z = u∘u from [u1²; R1² − h1]
/// with weights ¼ B'⁻¹ Cov(φ)⁻¹ B'⁻¹, B' = diag(u1, R1); the signs come from
/// stage 1. nullopt when invalid (a coordinate at the reference's, a negative
/// square, a singular system).
template <int D>
std::optional<Eigen::Matrix<double, D, 1>> chanStage2(const Problem<D>& problem,
                                                      const Stage1<D>& stage1) {
  if (!stage1.valid) return std::nullopt;
  const int ref = problem.pairs.front().a;
  const double h1 = problem.offset_sq[ref];
  Eigen::Matrix<double, D + 1, 1> diag;
  diag.template head<D>() = stage1.offset;
  diag[D] = stage1.r1;
  if (diag.cwiseAbs().minCoeff() < 1e-9 * problem.scale) return std::nullopt;
  const Eigen::Matrix<double, D + 1, 1> inv = diag.cwiseInverse();
  const Eigen::Matrix<double, D + 1, D + 1> w2 =
      0.25 * inv.asDiagonal() * stage1.information * inv.asDiagonal();
  Eigen::Matrix<double, D + 1, D> g2;
  g2.template topRows<D>().setIdentity();
  g2.row(D).setOnes();
  Eigen::Matrix<double, D + 1, 1> h2;
  h2.template head<D>() = stage1.offset.cwiseAbs2();
  h2[D] = stage1.r1 * stage1.r1 - h1;
  const Eigen::Matrix<double, D, D> normal = g2.transpose() * w2 * g2;
  const Eigen::LDLT<Eigen::Matrix<double, D, D>> ldlt(normal);
  if (!isRegular(ldlt)) return std::nullopt;
  const Eigen::Matrix<double, D, 1> z = ldlt.solve(g2.transpose() * w2 * h2);
  if (!z.allFinite() || z.minCoeff() < 0.0) return std::nullopt;
  Eigen::Matrix<double, D, 1> u;
  for (int d = 0; d < D; ++d) u[d] = std::copysign(std::sqrt(z[d]), stage1.offset[d]);
  return Eigen::Matrix<double, D, 1>(problem.anchors.col(ref) + u);
}

/// The closed form on D measurements.
template <int D>
struct MinimalRoots {
  bool singular = true;  ///< the D×D system of anchor offsets is singular
  std::vector<Eigen::Matrix<double, D, 1>> valid;
  /// Roots that failed R1 ≥ 0, R1 + r_i ≥ 0, with their worst violation (metres).
  std::vector<std::pair<Eigen::Matrix<double, D, 1>, double>> invalid;
};

/// |det T| / Π |t_j|: 1 for orthogonal anchor offsets, 0 when they are dependent.
template <int D>
double subsetConditioning(const Problem<D>& problem, const typename SubsetOf<D>::type& subset) {
  const int ref = problem.pairs.front().a;
  Eigen::Matrix<double, D, D> t;
  double norms = 1.0;
  for (int j = 0; j < D; ++j) {
    t.row(j) = (problem.anchors.col(problem.pairs[subset[j]].b) - problem.anchors.col(ref)).transpose();
    norms *= t.row(j).norm();
  }
  return norms > 0.0 ? std::abs(t.determinant()) / norms : 0.0;
}

/// The first D measurements when their anchors are well spread, else the best
/// spread D-subset. nullopt when every subset is singular.
template <int D>
std::optional<Subset<D>> chooseMinimalSubset(const Problem<D>& problem) {
  const Eigen::Index m = problem.size();
  if (m < D) return std::nullopt;
  Subset<D> first;
  for (int j = 0; j < D; ++j) first[j] = j;
  double best_value = subsetConditioning(problem, first);
  if (best_value >= 0.3 || m == D) {
    if (best_value <= 1e-10) return std::nullopt;
    return first;
  }
  Subset<D> best = first;
  Subset<D> subset;
  const auto consider = [&]() {
    const double value = subsetConditioning(problem, subset);
    if (value > best_value) {
      best_value = value;
      best = subset;
    }
  };
  if constexpr (D == 2) {
    for (subset[0] = 0; subset[0] < m; ++subset[0]) {
      for (subset[1] = subset[0] + 1; subset[1] < m; ++subset[1]) consider();
    }
  } else {
    for (subset[0] = 0; subset[0] < m; ++subset[0]) {
      for (subset[1] = subset[0] + 1; subset[1] < m; ++subset[1]) {
        for (subset[2] = subset[1] + 1; subset[2] < m; ++subset[2]) consider();
      }
    }
  }
  if (best_value <= 1e-10) return std::nullopt;
  return best;
}

/// Paper eqs. (18)–(21) generalised: u = P + q R1 from the D×D system, then
/// A R1² + B R1 + C = 0 with A = qᵀq − 1, B = 2 qᵀP, C = |P|² + h1 (ERRATA 17).
/// Both roots are returned, split by validity against all measurements with
/// `validity_sigmas` of slack. A negative discriminant (noise) gives the
/// double root −B/2A.
template <int D>
MinimalRoots<D> chanMinimal(const Problem<D>& problem, const typename SubsetOf<D>::type& subset,
                            double validity_sigmas) {
  using Vec = Eigen::Matrix<double, D, 1>;
  MinimalRoots<D> out;
  const int ref = problem.pairs.front().a;
  const Vec s1 = problem.anchors.col(ref);
  const double h1 = problem.offset_sq[ref];
  Eigen::Matrix<double, D, D> t;
  Vec b;
  Vec r;
  double norms = 1.0;
  for (int j = 0; j < D; ++j) {
    const Eigen::Index k = subset[j];
    const int i = problem.pairs[k].b;
    const Vec offset = problem.anchors.col(i) - s1;
    t.row(j) = offset.transpose();
    norms *= offset.norm();
    r[j] = problem.r[k];
    b[j] = 0.5 * (offset.squaredNorm() + problem.offset_sq[i] - h1 - r[j] * r[j]);
  }
  const double det = t.determinant();
  if (!(norms > 0.0) || !(std::abs(det) > 1e-10 * norms)) return out;
  out.singular = false;
  const Eigen::Matrix<double, D, D> t_inv = t.inverse();
  const Vec p0 = t_inv * b;
  const Vec q = -(t_inv * r);
  const double a_coef = q.squaredNorm() - 1.0;
  const double b_coef = 2.0 * q.dot(p0);
  const double c_coef = p0.squaredNorm() + h1;

  std::array<double, 2> roots{};
  int root_count = 0;
  if (std::abs(a_coef) < 1e-12) {
    // q on the unit sphere: one root went to infinity.
    if (std::abs(b_coef) > 1e-300) roots[root_count++] = -c_coef / b_coef;
  } else {
    const double disc = std::max(b_coef * b_coef - 4.0 * a_coef * c_coef, 0.0);
    const double half = -0.5 * (b_coef + std::copysign(std::sqrt(disc), b_coef));
    if (half == 0.0) {
      roots[root_count++] = 0.0;
    } else {
      roots[root_count++] = half / a_coef;
      roots[root_count++] = c_coef / half;
    }
    if (root_count == 2 && roots[0] == roots[1]) root_count = 1;
  }
  const double sigma_max = problem.sigma.maxCoeff();
  for (int j = 0; j < root_count; ++j) {
    const double r1 = roots[j];
    if (!std::isfinite(r1)) continue;
    const Vec p = s1 + p0 + q * r1;
    if (!p.allFinite()) continue;
    // Worst violation of R1 ≥ 0 and R_i = R1 + r_i ≥ 0, in metres beyond the slack.
    double violation = -r1 - validity_sigmas * sigma_max;
    for (Eigen::Index k = 0; k < problem.size(); ++k) {
      violation = std::max(violation, -(r1 + problem.r[k]) - validity_sigmas * problem.sigma[k]);
    }
    if (violation <= 1e-9 * problem.scale) {
      out.valid.push_back(p);
    } else {
      out.invalid.emplace_back(p, violation);
    }
  }
  return out;
}

}  // namespace rail_planner::uwb::internal
