// The Laplace–Beltrami operators that `dlap laplace --operator` and `dlap study comparison`
// select by name (METHOD §5, §6), behind one interface: build once, then apply to one or
// several functions given at the operator's evaluation sites.
//
// Sites: surfel centroids ṡ (row i = face i of the digital surface, = vertex i of Γ) for
// lh, combi, cot, cot-p, mesh, mesh-p, rloc, rloc-p; pointels (row i = vertex i of ∂_h M)
// for quad, quad-p and degoes. The caller evaluates its function at ξ(site) (or at the site
// when the surface is unknown) and compares with the truth at ξ(site).
#ifndef DLAP_APPS_OPERATORS_H
#define DLAP_APPS_OPERATORS_H

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dlap/support/kernel.h"
#include "dlap/surface/digital_surface.h"

namespace dlap::cli {

/// Every operator name, in the order of the documentation.
const std::vector<std::string>& operator_names();
/// One line per operator for --help.
std::string operator_help();

struct Operator_parameters {
  double t = 0;                ///< heat-kernel time of lh and mesh, mesh-p
  double r = 0;                ///< hat radius of rloc, rloc-p
  std::string method = "fast"; ///< lh: fast, dense or sparse
  double tolerance = 1e-12;    ///< lh sparse and L_MESH truncation
  bool area_weighted = false;  ///< rloc: area-weighted normalisation of Φ
};

using Projection = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

class Surface_operator {
 public:
  /// `surface` is the digital surface with its normals and measures estimated
  /// (estimate_normals); `xi` may be empty unless the operator's name ends in -p. Throws
  /// Input_error for an unknown name or a missing projection.
  Surface_operator(const std::string& name, const Digital_surface& surface, const Projection& xi,
                   const Operator_parameters& parameters);
  const std::string& name() const { return name_; }
  bool on_pointels() const { return on_pointels_; }
  /// The sites before projection, one row each.
  const Eigen::MatrixXd& sites() const { return sites_; }
  /// L f for each column of f (one row per site).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& f) const { return apply_(f); }
  /// What the operator was built with (t, r, nonzeros, ...), for JSON summaries.
  const nlohmann::json& info() const { return info_; }

 private:
  std::string name_;
  bool on_pointels_ = false;
  Eigen::MatrixXd sites_;
  std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)> apply_;
  nlohmann::json info_;
};

}  // namespace dlap::cli

#endif
