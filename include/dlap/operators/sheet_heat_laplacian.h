/// \file
/// L_h restricted to the sheet of each surfel, at chosen rows (METHOD §5):
///
///     (L_h^sheet f)(s) = 1 / (4 π t^2) Σ_{r ∈ S(s)} exp(-|ṙ - ṡ|^2 / (4t)) (f(r) - f(s)) μ(r),
///
/// where S(s) is the set of surfels reached from s along the surface (faces sharing an edge)
/// without leaving the ball of L_h's reach ρ = sqrt(4 t ln(1/ε)) around ṡ, ε = `tolerance`
/// (default 1e-12). The facing sheet of a thin part or of a thin gap lies in the ball but is
/// not reached along the surface within it, so it is left out; where the ball's surfels are
/// all reached (the kernel is coherent), the row is L_h's own up to the weights below ε.
///
/// A direct sum: O(|S(s)|) per row, for the rows asked (the surfels where L_h's kernel mixes
/// sheets, heat_kernel_normal_coherence()), in parallel.
#ifndef DLAP_SHEET_HEAT_LAPLACIAN_H
#define DLAP_SHEET_HEAT_LAPLACIAN_H

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "dlap/support/named_parameters.h"
#include "dlap/surface/digital_surface.h"

namespace dlap {

/// What sheet_restricted_heat_laplacian_rows() visited.
struct Sheet_rows_summary {
  std::size_t rows = 0;            ///< rows computed
  std::size_t least_reached = 0;   ///< fewest surfels of S(s) over the rows
  std::size_t most_reached = 0;    ///< most surfels of S(s) over the rows
  double reach = 0;                ///< ρ, a length
};

/// The rows `rows` (surfel indices) of L_h^sheet f (above) for the columns of `f` (n x m), with
/// the surface's measures μ (estimate_normals() first) and heat-kernel time `t` (a length²):
/// a rows.size() x m matrix, row k for surfel rows[k]. Named parameters: tolerance (ε, default
/// 1e-12), parallel (default true), callback (fraction done; false cancels: Error). Throws
/// Input_error for a bad t, a row out of range, or f without one row per surfel.
Eigen::MatrixXd sheet_restricted_heat_laplacian_rows(const Digital_surface& surface, double t,
                                                     const std::vector<std::size_t>& rows, const Eigen::MatrixXd& f,
                                                     const Named_parameters& np = {}, Sheet_rows_summary* summary = nullptr);

}  // namespace dlap

#endif
