// Box reads of a compressed image (issue #20): the slabs of dlap curvature read one after the
// other, with the index of places in the deflate stream (each slab inflates from the last place
// before it) and without it (each slab inflates from the stream's start, as before the index).
//   DLAP_BENCH_IMAGE=scan.nii.gz build/bench/bench_box_reads --benchmark_counters_tabular=true
// Without DLAP_BENCH_IMAGE: 256^3 random labels (16 MiB) written as .nii.gz in the temporary folder.
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "../src/io/volume_io_internal.h"
#include "dlap/io/volume_io.h"

namespace {

// A NIfTI-1 uint8 image of n^3 random labels 0..3, gzip-compressed.
std::string noise_image(int n) {
  const std::string path = (std::filesystem::temp_directory_path() / "dlap_bench_noise.nii.gz").string();
  if (std::filesystem::exists(path)) return path;
  std::string header(352, '\0');
  auto put = [&](std::size_t at, const void* v, std::size_t bytes) { header.replace(at, bytes, static_cast<const char*>(v), bytes); };
  const std::int32_t size = 348;
  const std::int16_t dim[8] = {3, std::int16_t(n), std::int16_t(n), std::int16_t(n), 1, 1, 1, 1}, type = 2, bits = 8;
  const float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1}, offset = 352, slope = 1;
  put(0, &size, 4), put(40, dim, 16), put(70, &type, 2), put(72, &bits, 2), put(76, pixdim, 32), put(108, &offset, 4);
  put(112, &slope, 4), put(344, "n+1", 4);
  gzFile out = gzopen(path.c_str(), "wb6");
  gzwrite(out, header.data(), unsigned(header.size()));
  std::string voxels(std::size_t(n) * n * n, '\0');
  std::uint64_t state = 1;
  for (char& v : voxels) v = char(((state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 61) & 3);
  gzwrite(out, voxels.data(), unsigned(voxels.size()));
  gzclose(out);
  return path;
}

std::string image() {
  const char* given = std::getenv("DLAP_BENCH_IMAGE");
  return given ? std::string(given) : noise_image(256);
}

// Slabs of state.range(0) layers, in order; range(1) = 1 with the index, 0 without.
void BM_SlabsInOrder(benchmark::State& state) {
  const std::string path = image();
  dlap::Image_info info;
  dlap::read_voxel_image(path, {}, &info, dlap::Voxel_box{{0, 0, 0}, {1, 1, 1}});
  const std::array<int, 3> d = info.image_dims;
  const int layers = int(state.range(0));
  const bool indexed = state.range(1) == 1;
  std::size_t voxels = 0;
  for (auto _ : state) {
    dlap::volume_detail::forget_inflate_indexes();
    for (int z = 0; z < d[2]; z += layers) {
      if (!indexed) dlap::volume_detail::forget_inflate_indexes();
      const dlap::Voxel_box box{{0, 0, z}, {d[0], d[1], std::min(layers, d[2] - z)}};
      voxels += dlap::read_voxel_image(path, {}, nullptr, box).count();
    }
  }
  benchmark::DoNotOptimize(voxels);
  state.counters["slabs"] = double((d[2] + layers - 1) / layers);
  state.counters["image_MiB"] = double(d[0]) * d[1] * d[2] / (1024.0 * 1024.0);
}
BENCHMARK(BM_SlabsInOrder)->ArgsProduct({{8, 32}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
