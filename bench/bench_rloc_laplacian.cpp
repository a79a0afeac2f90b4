// Building and applying the triangle-mesh operators of METHOD §6 on Γ^P of the unit sphere:
// L_COT, L_MESH (t = 0.1 h^(1/3), kernel cut-off ε = 1e-6) and L_R-LOC (r = h^(1/3), uniform
// and area weights). h = 1 / state.range(0); one function (z) per apply, whose l_inf and mean
// errors against Δ_S z = -2 z are reported as counters. Digitization and Γ^P are not timed.
//   build/bench/bench_rloc_laplacian --benchmark_counters_tabular=true
// L_MESH at h = 0.01 sums most of the 3.5e10 pairs (its kernel reaches across the sphere):
// minutes on a few cores; --benchmark_filter='-BM_MeshHeat.*/100' leaves it out.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <map>
#include <memory>

#include "dlap/operators/classical_laplacians.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/operators/rloc_laplacian.h"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;
}

struct Projected_dual {
  dlap::Surface_mesh mesh;
  Eigen::VectorXd z;
  double h;
};

// Γ^P of the digital unit sphere at h = 1 / N, built once per N.
const Projected_dual& projected_dual(int N) {
  static std::map<int, std::unique_ptr<Projected_dual>> cache;
  auto& slot = cache[N];
  if (!slot) {
    const double h = 1.0 / N;
    const dlap::Sphere_shape sphere;
    const dlap::Digital_surface s(dlap::gauss_digitize(sphere, h));
    slot = std::make_unique<Projected_dual>();
    slot->h = h;
    slot->mesh = dlap::make_projected_dual_triangulation(s, [&](const dlap::Point_3& p) {
      const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
      return dlap::Point_3(q.x(), q.y(), q.z());
    });
    slot->z.resize(Eigen::Index(slot->mesh.number_of_vertices()));
    for (auto v : slot->mesh.vertices()) slot->z[Eigen::Index(std::size_t(v))] = slot->mesh.point(v).z();
  }
  return *slot;
}

void report(benchmark::State& state, const Projected_dual& g, const Eigen::VectorXd& Lz) {
  const Eigen::VectorXd error = (Lz + 2 * g.z).cwiseAbs();
  state.counters["h"] = g.h;
  state.counters["vertices"] = double(g.mesh.number_of_vertices());
  state.counters["linf_z"] = error.maxCoeff();
  state.counters["mean_z"] = error.mean();
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_CotangentLaplacian(benchmark::State& state) {
  const Projected_dual& g = projected_dual(int(state.range(0)));
  Eigen::VectorXd Lz;
  for (auto _ : state) {
    const Eigen::SparseMatrix<double> L = dlap::cotangent_laplacian(g.mesh);
    Lz = L * g.z;
    benchmark::DoNotOptimize(Lz.data());
  }
  report(state, g, Lz);
}

// The same from the parts Q and D (what L_R-LOC uses): D^-1 (Q z), no matrix product.
void BM_CotangentLaplacianParts(benchmark::State& state) {
  const Projected_dual& g = projected_dual(int(state.range(0)));
  Eigen::VectorXd Lz;
  for (auto _ : state) {
    Eigen::SparseMatrix<double> Q;
    Eigen::VectorXd D;
    dlap::cotangent_laplacian(g.mesh, Q, D);
    Lz = (Q * g.z).cwiseQuotient(D);
    benchmark::DoNotOptimize(Lz.data());
  }
  report(state, g, Lz);
}

void BM_MeshHeatLaplacian(benchmark::State& state) {
  const Projected_dual& g = projected_dual(int(state.range(0)));
  const double t = 0.1 * std::cbrt(g.h), epsilon = 1e-6;
  Eigen::VectorXd Lz;
  for (auto _ : state) {
    const dlap::Point_heat_laplacian L = dlap::mesh_heat_laplacian(g.mesh, dlap::parameters::t(t).tolerance(epsilon));
    Lz = L.apply(g.z);
    benchmark::DoNotOptimize(Lz.data());
  }
  report(state, g, Lz);
  state.counters["t"] = t;
}

template <dlap::Rloc_weights weights>
void BM_RlocLaplacian(benchmark::State& state) {
  const Projected_dual& g = projected_dual(int(state.range(0)));
  const double r = dlap::rloc_radius(g.h);
  Eigen::VectorXd Lz;
  for (auto _ : state) {
    const dlap::Rloc_laplacian L(g.mesh, dlap::parameters::radius(r).rloc_weights(weights));
    Lz = L.apply(g.z);
    benchmark::DoNotOptimize(Lz.data());
  }
  report(state, g, Lz);
  state.counters["r"] = r;
}

// Apply alone (the operator built once), 3 functions at a time: the cost inside an iterative solver.
void BM_RlocLaplacianApplyOnly(benchmark::State& state) {
  const Projected_dual& g = projected_dual(int(state.range(0)));
  const dlap::Rloc_laplacian L(g.mesh, dlap::parameters::radius(dlap::rloc_radius(g.h)));
  Eigen::MatrixXd u(g.z.size(), 3);
  for (auto v : g.mesh.vertices()) {
    const auto& p = g.mesh.point(v);
    u.row(Eigen::Index(std::size_t(v))) << p.x(), p.y(), p.z();
  }
  for (auto _ : state) benchmark::DoNotOptimize(L.apply(u));
  state.counters["vertices"] = double(L.size());
  state.counters["functions"] = 3;
}

}  // namespace

BENCHMARK(BM_CotangentLaplacian)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_CotangentLaplacianParts)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_RlocLaplacian, dlap::Rloc_weights::uniform)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_TEMPLATE(BM_RlocLaplacian, dlap::Rloc_weights::area)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_RlocLaplacianApplyOnly)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MeshHeatLaplacian)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
