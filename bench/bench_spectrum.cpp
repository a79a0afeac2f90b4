// Spectra and geodesics on the unit sphere (issue: spectra, heat diffusion, geodesics):
//  - BM_HeatLaplacianEigenpairs: the first 16 eigenpairs of L_h (exact product, Spectra's
//    Cholesky mode) at h = 1 / range(0), t = h (range(1) = 0) or t = 0.1 h^(1/3) (range(1) = 1);
//  - BM_CotangentEigenpairs: the same for L_COT on Γ^P (shift-invert, sparse LDLᵀ);
//  - BM_HeatMethodPrecomputation / BM_HeatMethodSolve: CGAL's heat method (direct mode) on Γ^P
//    and on the triangulated digital surface at h = 1 / range(0): the precomputation (two
//    sparse factorisations) and one distance query.
// Digitization, II normals and μ are not timed. Memory: `basis_MiB` is the Krylov basis the
// eigensolver allocates, `peak_rss_MiB` the process's peak so far (benchmarks run in order).
//   build/bench/bench_spectrum --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <map>
#include <memory>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/applications/geodesics.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/applications/spectrum.h"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

// The digital sphere at h = 1 / N with μ from II normals, and Γ^P, built once per N.
struct Sphere {
  dlap::Digital_surface surface;
  std::vector<double> mu;
  dlap::Surface_mesh gamma_p, digital;
};

const Sphere& sphere_for(int N) {
  static std::map<int, std::unique_ptr<Sphere>> cache;
  auto& slot = cache[N];
  if (!slot) {
    const double h = 1.0 / N;
    const dlap::Sphere_shape shape;
    slot = std::make_unique<Sphere>();
    slot->surface = dlap::Digital_surface(dlap::gauss_digitize(shape, h));
    dlap::estimate_normals(slot->surface, dlap::Normal_estimator::ii);
    slot->mu = slot->surface.measures();
    slot->gamma_p = dlap::make_projected_dual_triangulation(slot->surface, [&](const dlap::Point_3& p) {
      const Eigen::Vector3d q = shape.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
      return dlap::Point_3(q[0], q[1], q[2]);
    });
    slot->digital = dlap::triangulated_copy(slot->surface.mesh());
  }
  return *slot;
}

void BM_HeatLaplacianEigenpairs(benchmark::State& state) {
  const int N = int(state.range(0));
  const Sphere& s = sphere_for(N);
  const double h = 1.0 / N, t = state.range(1) == 0 ? h : 0.1 * std::cbrt(h);
  const dlap::Heat_laplacian L(s.surface.half_lattice(), s.mu, h, t);
  dlap::Spectrum_options o;
  o.count = 16;
  dlap::Eigenpairs e;
  for (auto _ : state) benchmark::DoNotOptimize(e = dlap::heat_laplacian_eigenpairs(L, o));
  state.counters["h"] = h;
  state.counters["t"] = t;
  state.counters["surfels"] = double(L.size());
  state.counters["products"] = double(e.operations);
  state.counters["lambda1"] = e.values[1];
  // 16 + 8 eigenpairs computed, a Krylov basis of max(2 * 24 + 20, 3 * 24) = 72 vectors.
  state.counters["basis_MiB"] = double(L.size()) * 72.0 * 8.0 / (1024.0 * 1024.0);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_CotangentEigenpairs(benchmark::State& state) {
  const Sphere& s = sphere_for(int(state.range(0)));
  dlap::Spectrum_options o;
  o.count = 16;
  dlap::Eigenpairs e;
  for (auto _ : state) benchmark::DoNotOptimize(e = dlap::cotangent_eigenpairs(s.gamma_p, o));
  state.counters["surfels"] = double(s.gamma_p.number_of_vertices());
  state.counters["solves"] = double(e.operations);
  state.counters["factor_nonzeros"] = e.factor_nonzeros;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

const dlap::Surface_mesh& mesh_for(const benchmark::State& state) {
  const Sphere& s = sphere_for(int(state.range(0)));
  return state.range(1) == 0 ? s.gamma_p : s.digital;
}

void BM_HeatMethodPrecomputation(benchmark::State& state) {
  const dlap::Surface_mesh& mesh = mesh_for(state);
  for (auto _ : state) {
    dlap::Heat_method_distances heat(mesh);
    benchmark::DoNotOptimize(&heat);
  }
  state.SetLabel(state.range(1) == 0 ? "Gamma^P" : "digital surface");
  state.counters["vertices"] = double(mesh.number_of_vertices());
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_HeatMethodSolve(benchmark::State& state) {
  const dlap::Surface_mesh& mesh = mesh_for(state);
  dlap::Heat_method_distances heat(mesh);
  const dlap::Vertex_index source = dlap::nearest_vertex(mesh, dlap::Point_3(0, 0, 1));
  // Alternate two sources: a repeated source would be answered from CGAL's cache.
  const dlap::Vertex_index other = dlap::nearest_vertex(mesh, dlap::Point_3(1, 0, 0));
  bool flip = false;
  std::vector<double> d(mesh.number_of_vertices());
  for (auto _ : state) {
    heat.distances(flip ? other : source, CGAL::make_property_map(d));
    benchmark::DoNotOptimize(d.data());
    flip = !flip;
  }
  state.SetLabel(state.range(1) == 0 ? "Gamma^P" : "digital surface");
  state.counters["vertices"] = double(mesh.number_of_vertices());
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

}  // namespace

BENCHMARK(BM_HeatLaplacianEigenpairs)->ArgsProduct({{20, 50}, {0, 1}})->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_CotangentEigenpairs)->Args({50})->Args({100})->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_HeatMethodPrecomputation)->ArgsProduct({{100}, {0, 1}})->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_HeatMethodSolve)->ArgsProduct({{100}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_MAIN();
