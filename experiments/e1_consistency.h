// Experiment E1 of METHOD §8 (`dlap study consistency`): pointwise consistency of L_h on the
// unit sphere, u in {z, x^2, e^x}, t = c h^alpha for alpha in {1, 2/3, 1/3, 1/6, 1/12} and
// c in {0.1, 1}: l∞ and mean error vs h and the fitted rates γ.
#ifndef DLAP_EXPERIMENTS_E1_CONSISTENCY_H
#define DLAP_EXPERIMENTS_E1_CONSISTENCY_H

#include <optional>
#include <string>
#include <vector>

namespace dlap::experiments {

struct Consistency_study {
  std::vector<double> h_list;
  bool quick = false;
  std::string normals = "ii";  ///< ii, true or both
  std::optional<double> radius_k;
  std::string out = "doc/results/e1";
  std::string plot_script;
  bool no_plot = false;
  bool json = false;
  bool quiet = false;

  /// The whole experiment: tables in `out` (rewritten after each step), plots, a summary on
  /// stdout. Returns the exit code.
  int run() const;
};

}  // namespace dlap::experiments

#endif
