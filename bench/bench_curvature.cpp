// Mean curvature estimators (METHOD §7, experiment E3): time and accuracy of each on the Goursat
// surface (h = 0.3, 0.2, 0.1) and on the unit sphere (h = 0.01), all from the same digital
// surface and II normals:
//   II      Ĥ_II with its normals, R = 3 h^(1/3) (DGtal's comparison radius) and 2 h^(1/3)
//   II-cov  (k1 + k2) / 2 from the II covariance (ii_curvature.h), R = 3 h^(1/3)
//   L_h     Ĥ_{L_h}, t = c h^(1/3): c = 0.5 (heat_mean_curvature_time's default), 1.5 (suits the
//           Goursat surface's larger radii of curvature) and L_h's own c = 0.1
//   jet     CGAL jet fitting, degree 2, R = h^(1/3) (METHOD §7)
//   CNC     constant corrected normal current, R = h^(1/3), and DGtal's R = h^(1/2)
//   ICNC    interpolated corrected normal current, R = h^(1/3)
// The corrected measures, L_h and the jet use the II normals of radius 3 h^(1/3) (computed once,
// outside the timing). Counters: l∞ and mean error against H(ξ(ṡ)), surfels, h.
//   build-curv/bench/bench_curvature --benchmark_counters_tabular=true
//   build-curv/bench/bench_curvature --benchmark_filter='goursat/0.1'   (one case)
// The jet on the sphere at h = 0.01 fits 2,200 points per surfel: minutes, not seconds.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dlap/support/parallel.h"
#include "dlap/estimation/corrected_curvature.h"
#include "dlap/volume/digitization.h"
#include "dlap/estimation/ii_curvature.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/jet_curvature.h"
#include "dlap/applications/mean_curvature.h"
#include "dlap/estimation/normal_estimation.h"

namespace {

using namespace dlap;

// One digitization with its II normals, μ and true H, shared by the estimators of a case.
struct Case {
  std::unique_ptr<Implicit_shape> shape;
  double h = 0;
  Digital_surface surface;
  std::vector<double> truth;
  Surface_mesh::Property_map<Face_index, double> H;
};

Case& case_for(const std::string& shape, double h) {
  static std::map<std::pair<std::string, double>, std::unique_ptr<Case>> cache;
  std::unique_ptr<Case>& c = cache[{shape, h}];
  if (c) return *c;
  c = std::make_unique<Case>();
  c->shape = make_shape(shape, {});
  c->h = h;
  c->surface = Digital_surface(gauss_digitize(*c->shape, h));
  estimate_normals(c->surface, Normal_estimator::ii, parameters::radius_k(3.0));
  c->H = c->surface.mesh().add_property_map<Face_index, double>("f:H").first;
  const std::size_t n = c->surface.number_of_surfels();
  c->truth.resize(n);
  const auto centroids = c->surface.centroid_map();
  const Implicit_shape& s = *c->shape;
  dlap::internal::parallel_for_each_index(n, [&](std::size_t i) {
    const Point_3& p = centroids[Face_index(Surface_mesh::size_type(i))];
    c->truth[i] = s.mean_curvature(s.project(Eigen::Vector3d(p.x(), p.y(), p.z())));
  });
  return *c;
}

void report(benchmark::State& state, const Case& c) {
  double worst = 0, sum = 0;
  for (std::size_t i = 0; i < c.truth.size(); ++i) {
    const double e = std::abs(c.H[Face_index(Surface_mesh::size_type(i))] - c.truth[i]);
    worst = std::max(worst, e);
    sum += e;
  }
  state.counters["h"] = c.h;
  state.counters["surfels"] = double(c.truth.size());
  state.counters["linf"] = worst;
  state.counters["mean"] = sum / double(c.truth.size());
}

enum Estimator { ii3, ii2, ii_cov, heat_c05, heat_c15, heat_c01, jet, cnc, cnc_dgtal, icnc };

void BM_MeanCurvature(benchmark::State& state, const std::string& shape, double h, Estimator estimator) {
  Case& c = case_for(shape, h);
  Surface_mesh& mesh = c.surface.mesh();
  const Digital_surface& surface = c.surface;
  for (auto _ : state) {
    switch (estimator) {
      case ii3:
      case ii2: {
        auto n = mesh.add_property_map<Face_index, Vector_3>("f:bench_normal").first;
        estimate_ii_normals(surface, n, c.H, parameters::radius_k(estimator == ii3 ? 3.0 : 2.0));
        break;
      }
      case ii_cov: {
        auto k1 = mesh.add_property_map<Face_index, double>("f:k1").first, k2 = mesh.add_property_map<Face_index, double>("f:k2").first;
        auto d1 = mesh.add_property_map<Face_index, Vector_3>("f:d1").first, d2 = mesh.add_property_map<Face_index, Vector_3>("f:d2").first;
        estimate_ii_principal_curvatures(surface, k1, k2, d1, d2, parameters::radius_k(3.0));
        for (Face_index f : mesh.faces()) c.H[f] = 0.5 * (k1[f] + k2[f]);
        break;
      }
      case heat_c05:
        estimate_heat_laplacian_mean_curvature(surface, c.H);
        break;
      case heat_c15:
        estimate_heat_laplacian_mean_curvature(surface, c.H, parameters::t_coefficient(1.5));
        break;
      case heat_c01:
        estimate_heat_laplacian_mean_curvature(surface, c.H, parameters::t_coefficient(0.1));
        break;
      case jet:
        estimate_jet_mean_curvatures(surface, c.H);
        break;
      case cnc:
        estimate_corrected_mean_curvatures(surface, c.H, Corrected_normal_field::constant);
        break;
      case cnc_dgtal:
        estimate_corrected_mean_curvatures(surface, c.H, Corrected_normal_field::constant,
                                           parameters::radius(std::sqrt(h)));
        break;
      case icnc:
        estimate_corrected_mean_curvatures(surface, c.H, Corrected_normal_field::interpolated);
        break;
    }
  }
  report(state, c);
}

const char* name_of(Estimator e) {
  switch (e) {
    case ii3: return "II_R3";
    case ii2: return "II_R2";
    case ii_cov: return "II_cov_R3";
    case heat_c05: return "Lh_c0.5";
    case heat_c15: return "Lh_c1.5";
    case heat_c01: return "Lh_c0.1";
    case jet: return "jet_R1";
    case cnc: return "CNC_R1";
    case cnc_dgtal: return "CNC_sqrt_h";
    case icnc: return "ICNC_R1";
  }
  return "";
}

const int registered = [] {
  const std::vector<std::pair<std::string, double>> cases{{"goursat", 0.3}, {"goursat", 0.2}, {"goursat", 0.1}, {"sphere", 0.01}};
  for (const auto& [shape, h] : cases)
    for (Estimator e : {ii3, ii2, ii_cov, heat_c05, heat_c15, heat_c01, cnc, cnc_dgtal, icnc, jet}) {
      char h_text[16];
      std::snprintf(h_text, sizeof h_text, "%g", h);
      const std::string name = "MeanCurvature/" + shape + "/" + h_text + "/" + name_of(e);
      benchmark::RegisterBenchmark(name.c_str(), [shape = shape, h = h, e](benchmark::State& state) {
        BM_MeanCurvature(state, shape, h, e);
      })->Unit(benchmark::kSecond)->Iterations(1);
    }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
