// Experiment E4 of METHOD §8 (`dlap study spectrum`): the first eigenvalues of L_h (three
// schedules of t) and of L_COT on Γ and Γ^P on the unit sphere against -l(l+1), with the
// eigenvalues λ_l(t) of the continuous Gaussian-kernel operator, and geodesic distances by
// the heat method against the great circle.
#ifndef DLAP_EXPERIMENTS_E4_SPECTRUM_H
#define DLAP_EXPERIMENTS_E4_SPECTRUM_H

#include <cstddef>
#include <string>
#include <vector>

namespace dlap::experiments {

struct Spectrum_study {
  std::vector<double> h_list;
  bool quick = false;
  int count = 16;
  std::string normals = "ii";  ///< ii or true
  std::string out = "doc/results/e4";
  std::string plot_script;
  bool no_plot = false;
  bool no_geodesics = false;
  std::size_t exact_vertices = 8000;  ///< exact polyhedral geodesics up to this size (quadratic)
  bool json = false;
  bool quiet = false;

  /// The whole experiment: tables in `out` (rewritten after each step), plots, a summary on
  /// stdout. Returns the exit code.
  int run() const;
};

}  // namespace dlap::experiments

#endif
