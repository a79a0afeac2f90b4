// Applying L_h (alpha = 1/3, c = 0.1) on the unit sphere with II normals: the exact lattice
// convolution against the dense pairwise reference (issue: operator). h = 1 / state.range(0),
// state.range(1) functions at once. BM_Convolution: the full lattice against the band (issue
// #19) at t = 4 voxel² (a kernel of a few voxels, as for real scans), same surfaces.
//   build/bench/bench_heat_laplacian --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <map>
#include <memory>
#include <vector>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

// One operator per h, built once (digitization, II normals and μ are not timed).
const dlap::Heat_laplacian& operator_for(int N) {
  static std::map<int, std::unique_ptr<dlap::Heat_laplacian>> cache;
  auto& slot = cache[N];
  if (!slot) {
    const double h = 1.0 / N;
    const auto volume = dlap::gauss_digitize(dlap::Sphere_shape(), h);
    dlap::Digital_surface s(volume);
    dlap::estimate_normals(s, dlap::Normal_estimator::ii);
    slot = std::make_unique<dlap::Heat_laplacian>(s);
  }
  return *slot;
}

Eigen::MatrixXd functions(const dlap::Heat_laplacian& L, int m) {
  Eigen::MatrixXd f(Eigen::Index(L.size()), m);
  const std::vector<std::array<int, 3>> q = L.half_lattice();
  for (Eigen::Index i = 0; i < f.rows(); ++i)
    for (int c = 0; c < m; ++c) f(i, c) = 0.5 * q[std::size_t(i)][c % 3] * L.h();
  return f;
}

template <bool dense>
void BM_ApplyHeatLaplacian(benchmark::State& state) {
  const dlap::Heat_laplacian& L = operator_for(int(state.range(0)));
  const Eigen::MatrixXd f = functions(L, int(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(dense ? L.apply_dense(f) : L.apply(f));
  state.counters["h"] = L.h();
  state.counters["surfels"] = double(L.size());
  state.counters["functions"] = double(state.range(1));
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

template <dlap::Heat_kernel_evaluation evaluation>
void BM_Convolution(benchmark::State& state) {
  const dlap::Heat_laplacian& base = operator_for(int(state.range(0)));
  const double h = base.h();
  const dlap::Heat_laplacian L(base.half_lattice(), std::vector<double>(base.measures().data(), base.measures().data() + base.size()),
                               h, 4.0 * h * h, evaluation);
  const Eigen::MatrixXd f = functions(L, int(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(L.apply(f));
  const dlap::Heat_laplacian_plan plan = L.plan(state.range(1));
  state.counters["surfels"] = double(L.size());
  state.counters["functions"] = double(state.range(1));
  state.counters["estimated_s"] = plan.seconds();
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Convolution, dlap::Heat_kernel_evaluation::full_lattice)
    ->ArgsProduct({{50, 100, 200}, {1, 3}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_Convolution, dlap::Heat_kernel_evaluation::banded)
    ->ArgsProduct({{50, 100, 200}, {1, 3}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_ApplyHeatLaplacian, false)
    ->ArgsProduct({{25, 50, 100, 200}, {1, 3}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_ApplyHeatLaplacian, true)->ArgsProduct({{25, 50}, {1, 3}})->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
