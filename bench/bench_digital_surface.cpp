// Digitization plus surface extraction into a Surface_mesh (issue: foundation), unit ball.
//   build/bench/bench_digital_surface --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/shapes/implicit_shapes.h"

namespace {

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// h = 1 / state.range(0)
void BM_DigitizeAndBuildSurface(benchmark::State& state) {
  const dlap::Sphere_shape ball;
  const double h = 1.0 / double(state.range(0));
  std::size_t surfels = 0, voxels = 0;
  for (auto _ : state) {
    const auto volume = dlap::gauss_digitize(ball, h);
    const dlap::Digital_surface surface(volume);
    surfels = surface.number_of_surfels();
    voxels = volume.size();
    benchmark::DoNotOptimize(surfels);
  }
  state.counters["h"] = h;
  state.counters["voxels"] = double(voxels);
  state.counters["surfels"] = double(surfels);
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_DigitizeOnly(benchmark::State& state) {
  const dlap::Sphere_shape ball;
  const double h = 1.0 / double(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(dlap::gauss_digitize(ball, h).size());
  state.counters["h"] = h;
}

void BM_BuildSurfaceOnly(benchmark::State& state) {
  const dlap::Sphere_shape ball;
  const double h = 1.0 / double(state.range(0));
  const auto volume = dlap::gauss_digitize(ball, h);
  for (auto _ : state) benchmark::DoNotOptimize(dlap::Digital_surface(volume).number_of_surfels());
  state.counters["h"] = h;
}

}  // namespace

BENCHMARK(BM_DigitizeAndBuildSurface)->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DigitizeOnly)->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildSurfaceOnly)->Arg(25)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
