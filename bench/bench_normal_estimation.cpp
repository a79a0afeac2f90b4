// II normals and Ĥ_II on the unit sphere, R = 2 h^(1/3): the row-sum implementation against
// the brute-force ball scan (issue: normals). h = 1 / state.range(0).
//   build/bench/bench_normal_estimation --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

template <bool brute_force>
void BM_IINormals(benchmark::State& state) {
  const dlap::Sphere_shape ball;
  const double h = 1.0 / double(state.range(0));
  const auto volume = dlap::gauss_digitize(ball, h);
  dlap::Digital_surface surface(volume);
  auto normals = surface.mesh().add_property_map<dlap::Face_index, dlap::Vector_3>("f:normal").first;
  auto curvature = surface.mesh().add_property_map<dlap::Face_index, double>("f:ii_mean_curvature").first;
  dlap::II_summary summary;
  for (auto _ : state) {
    if constexpr (brute_force)
      summary = dlap::estimate_ii_normals_brute_force(surface, normals, curvature);
    else
      summary = dlap::estimate_ii_normals(surface, normals, curvature);
  }
  state.counters["h"] = h;
  state.counters["surfels"] = double(surface.number_of_surfels());
  state.counters["R_over_h"] = summary.radius / h;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK_TEMPLATE(BM_IINormals, false)->Arg(25)->Arg(33)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_IINormals, true)->Arg(25)->Arg(33)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_MAIN();
