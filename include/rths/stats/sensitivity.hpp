// Which uncertain parameter drives each criterion: rank correlations (Spearman, PRCC) for any
// sampled study, and Sobol indices for studies sampled with the Saltelli design.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rths/io/results_file.hpp"
#include "rths/io/table.hpp"

namespace rths {

struct Correlation {
  double rho = 0.0;      ///< coefficient in [−1, 1]; NaN when undefined (constant input)
  double p_value = 1.0;  ///< two-sided, from the t distribution
  std::size_t n = 0;     ///< pairs used
};

/// Ranks with ties given their average rank (1-based).
std::vector<double> ranks(std::span<const double> v);

/// Spearman's rank correlation of x and y (pairs with a NaN are dropped);
/// p from t = ρ √((n − 2)/(1 − ρ²)) with n − 2 degrees of freedom.
Correlation spearman(std::span<const double> x, std::span<const double> y);

/// Partial rank correlation coefficient of each parameter with y, controlling for the others:
/// the correlation of the residuals of rank(x_i) and rank(y) regressed (least squares, with an
/// intercept) on the ranks of the other parameters. p from t with n − 2 − (p − 1) degrees of freedom.
std::vector<Correlation> prcc(const std::vector<std::vector<double>>& parameters, std::span<const double> y);

struct SobolIndices {
  double first = 0.0, first_low = 0.0, first_high = 0.0;  ///< S_i and its bootstrap 95 % interval
  double total = 0.0, total_low = 0.0, total_high = 0.0;  ///< S_Ti and its bootstrap 95 % interval
};

/// First-order (Saltelli et al. 2010, Table 2 (b)) and total (Jansen 1999) indices from the
/// model outputs on the design blocks: f(A), f(B) and f(AB_i), each of N values. The
/// first-order estimator is applied to outputs centred by the mean of f(A) and f(B) of the same
/// (re)sample, (1/N) Σ (f_B − f̂0)(f_ABi − f_A) / V̂, as Sobol' (2001) recommends: uncentred, its
/// variance grows with the square of the outputs' mean, and J's mean (tens of %) dwarfs its
/// spread. Centred, both estimates and their intervals are invariant to an additive constant
/// (up to rounding). Rows with a NaN are dropped. The
/// intervals are percentile intervals over `bootstrap` resamples of the rows, drawn by a
/// counter-based generator from `seed` (so they are reproducible).
std::vector<SobolIndices> sobol_indices(std::span<const double> f_a, std::span<const double> f_b,
                                        const std::vector<std::vector<double>>& f_ab, int bootstrap = 1000,
                                        std::uint64_t seed = 1);

/// Tables for `rths sensitivity`: per controller × case × motion × J and parameter, Spearman and
/// PRCC with p-values; for Saltelli studies also the Sobol indices with intervals.
std::vector<Table> sensitivity_tables(const ResultsFile& results, int bootstrap = 1000);

}  // namespace rths
