// Rigid 2D alignment of point pairs, the one routine for every layer (trajectory error in
// eval, the PDR error and anchoring in pdr, the registrations of session placement in graph).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pipeline/core/se2.h"

namespace rs {

// reference_from_estimate minimizing sum_k |reference_k - T estimate_k|^2 over rotations and
// translations, no scale (Umeyama 1991, Eqs. 38-42 with c = 1; the 2D Kabsch solution).
// Uses the first min(sizes) pairs; needs at least 2, returns identity otherwise.
Se2 AlignSe2(const std::vector<Eigen::Vector2d>& estimate,
             const std::vector<Eigen::Vector2d>& reference);

// Weighted: minimizing sum_k w_k |reference_k - T estimate_k|^2 (the same closed form on the
// weighted means and cross-covariance; AlignSe2 is this with every weight 1). With rotate =
// false the rotation is the identity and T the difference of the weighted means. Uses the
// first min(sizes) pairs; identity when the weights sum to 0 or, with rotate, fewer than 2
// are positive. Weights must be >= 0.
Se2 AlignSe2Weighted(const std::vector<Eigen::Vector2d>& estimate,
                     const std::vector<Eigen::Vector2d>& reference,
                     const std::vector<double>& weights, bool rotate = true);

}  // namespace rs
