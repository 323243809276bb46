// Rigid 2D alignment of point pairs, the one routine for every layer (trajectory error in
// eval, the PDR error and anchoring in pdr).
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

}  // namespace rs
