// Building and applying the polygonal Laplacians (polygonal_laplacians.h) on the digital unit
// sphere ∂_h M: L_QUAD (Alexa–Wardetzky) and de Goes et al. with the II normals as corrected
// normals. h = 1 / state.range(0); apply: L = D^-1 Q times state.range(1) pointel functions.
// Digitization, ∂_h M and II normals are built once per h and not timed.
//   build/bench/bench_polygonal_laplacians --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <map>
#include <memory>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/polygonal_laplacians.h"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

struct Sphere_case {
  dlap::Digital_surface surface;
};

const Sphere_case& sphere_for(int N) {
  static std::map<int, std::unique_ptr<Sphere_case>> cache;
  auto& slot = cache[N];
  if (!slot) {
    const double h = 1.0 / N;
    const auto volume = dlap::gauss_digitize(dlap::Sphere_shape(), h);
    slot = std::make_unique<Sphere_case>();
    slot->surface = dlap::Digital_surface(volume);
    dlap::estimate_normals(slot->surface, dlap::Normal_estimator::ii);
  }
  return *slot;
}

enum Operator { quad = 0, de_goes_ii = 1 };

dlap::Polygonal_laplacian build(const Sphere_case& s, Operator op) {
  const dlap::Surface_mesh& mesh = s.surface.mesh();
  return op == quad ? dlap::alexa_wardetzky_laplacian(mesh)
                    : dlap::de_goes_laplacian(mesh, dlap::parameters::face_normal_map(s.surface.normal_map()));
}

void counters(benchmark::State& state, const Sphere_case& s, const dlap::Polygonal_laplacian& P) {
  state.counters["h"] = s.surface.h();
  state.counters["pointels"] = double(s.surface.mesh().number_of_vertices());
  state.counters["surfels"] = double(s.surface.number_of_surfels());
  state.counters["nonzeros"] = double(P.Q.nonZeros());
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// Q and D (the per-face matrices and the sparse assembly), then L = D^-1 Q.
template <Operator op>
void BM_BuildPolygonalLaplacian(benchmark::State& state) {
  const Sphere_case& s = sphere_for(int(state.range(0)));
  dlap::Polygonal_laplacian P;
  for (auto _ : state) {
    P = build(s, op);
    benchmark::DoNotOptimize(P.laplacian());
  }
  counters(state, s, P);
}

template <Operator op>
void BM_ApplyPolygonalLaplacian(benchmark::State& state) {
  const Sphere_case& s = sphere_for(int(state.range(0)));
  const dlap::Polygonal_laplacian P = build(s, op);
  const Eigen::SparseMatrix<double> L = P.laplacian();
  Eigen::MatrixXd f(L.cols(), state.range(1));
  for (dlap::Vertex_index v : s.surface.mesh().vertices())
    for (Eigen::Index c = 0; c < f.cols(); ++c) f(Eigen::Index(std::size_t(v)), c) = s.surface.mesh().point(v)[int(c % 3)];
  Eigen::MatrixXd g;
  for (auto _ : state) {
    g.noalias() = L * f;
    benchmark::DoNotOptimize(g.data());
  }
  counters(state, s, P);
  state.counters["functions"] = double(state.range(1));
}

}  // namespace

BENCHMARK_TEMPLATE(BM_BuildPolygonalLaplacian, quad)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_BuildPolygonalLaplacian, de_goes_ii)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ApplyPolygonalLaplacian, quad)->ArgsProduct({{50, 100}, {1, 3}})->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ApplyPolygonalLaplacian, de_goes_ii)
    ->ArgsProduct({{50, 100}, {1, 3}})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
