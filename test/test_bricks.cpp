// Bricks with halos (volume/bricks.h): the owned boxes tile the volume, the halo follows the
// radius and the reach, and the pipeline on bricks gives the whole volume's results.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include <set>
#include <map>
#include <tuple>

#include "dlap/applications/mean_curvature.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/support/errors.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/bricks.h"
#include "dlap/io/mesh_output.h"
#include "dlap/io/slab_ply.h"

namespace {

using namespace dlap;

// A gyroid sheet |sin x cos y + sin y cos z + sin z cos x| <= 0.6 of period `period` voxels: thin
// walls and tunnels that every brick cuts through.
Binary_volume<> gyroid_sheet(int side, int period) {
  Binary_volume<> v({0, 0, 0}, {side, side, side}, 1.0);
  const double w = 2 * M_PI / period;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        const double x = w * i, y = w * j, z = w * k;
        const double g = std::sin(x) * std::cos(y) + std::sin(y) * std::cos(z) + std::sin(z) * std::cos(x);
        v.set({i, j, k}, std::abs(g) <= 0.6);
      }
  return v;
}

TEST(Bricks, OwnedBoxesTileTheVolumeAndReadBoxesAddTheHaloClipped) {
  const Lattice_point lower{-7, 3, 11};
  const std::array<int, 3> dims{50, 37, 23}, halo{5, 4, 9};
  const std::vector<Brick> bricks = make_bricks(lower, dims, 16, halo);
  ASSERT_EQ(bricks.size(), 4u * 3u * 2u);  // ceil(50/16) x ceil(37/16) x ceil(23/16)
  // Every voxel of the box is owned exactly once.
  std::vector<int> owners(std::size_t(dims[0]) * dims[1] * dims[2], 0);
  for (const Brick& b : bricks) {
    for (int z = b.lower[2]; z < b.lower[2] + b.dims[2]; ++z)
      for (int y = b.lower[1]; y < b.lower[1] + b.dims[1]; ++y)
        for (int x = b.lower[0]; x < b.lower[0] + b.dims[0]; ++x)
          ++owners[std::size_t(x - lower[0]) + dims[0] * (std::size_t(y - lower[1]) + dims[1] * std::size_t(z - lower[2]))];
    for (std::size_t a = 0; a < 3; ++a) {  // read = owned grown by the halo, inside the box
      EXPECT_EQ(b.read_lower[a], std::max(lower[a], b.lower[a] - halo[a]));
      EXPECT_EQ(b.read_lower[a] + b.read_dims[a], std::min(lower[a] + dims[a], b.lower[a] + b.dims[a] + halo[a]));
    }
  }
  EXPECT_TRUE(std::all_of(owners.begin(), owners.end(), [](int n) { return n == 1; }));
  // x fastest: the second brick follows along x, the last one ends at the box's corner.
  EXPECT_EQ(bricks[1].lower, (Lattice_point{lower[0] + 16, lower[1], lower[2]}));
  EXPECT_EQ(bricks.back().dims, (std::array<int, 3>{50 - 48, 37 - 32, 23 - 16}));

  EXPECT_THROW(make_bricks(lower, dims, 0, halo), Input_error);
  EXPECT_THROW(make_bricks(lower, {50, 0, 23}, 16, halo), Input_error);
  EXPECT_THROW(make_bricks(lower, dims, 16, {5, -1, 9}), Input_error);
}

TEST(Bricks, HaloIsTheRadiusPlusTheReachInVoxelsPlusTwo) {
  // ρ = sqrt(4 t ln(1/ε)) (every weight beyond it is below ε): 8.58 for t = 0.5, ε = 1e-16.
  const double rho = std::sqrt(4 * 0.5 * std::log(1e16));
  EXPECT_EQ(brick_halo_voxels(3.0, 0.5, {1, 1, 1}), (std::array<int, 3>{14, 14, 14}));  // 3 + 9 + 2
  EXPECT_EQ(brick_halo_voxels(3.0, 0.5, {1, 1, 2})[2], int(std::ceil((3.0 + rho) / 2)) + 2);  // 6 + 2
  EXPECT_EQ(brick_halo_voxels(0.3, 0.0, {0.1, 0.1, 0.1}), (std::array<int, 3>{5, 5, 5}));  // normals alone: 3 + 2
  EXPECT_THROW(brick_halo_voxels(-1, 0.5, {1, 1, 1}), Input_error);
  EXPECT_THROW(brick_halo_voxels(3, std::nan(""), {1, 1, 1}), Input_error);
  EXPECT_THROW(brick_halo_voxels(3, 0.5, {1, 0, 1}), Input_error);
}

TEST(Bricks, BrickVolumeKeepsTheLatticeAndRefusesABoxOutside) {
  Binary_volume<> v({2, 3, 4}, {6, 5, 4}, {0.5, 0.5, 1.5}, {1, 2, 3});
  v.set({3, 4, 5}, true);
  v.set({7, 7, 7}, true);
  const Brick b = make_bricks(v.lower(), v.dims(), 3, {1, 1, 1})[0];  // owns [2,5) x [3,6) x [4,7)
  const Binary_volume<> part = brick_volume(v, b);
  EXPECT_EQ(part.lower(), b.read_lower);
  EXPECT_EQ(part.count(), 1u);  // (7, 7, 7) is outside the read box [2,6) x [3,7) x [4,8)
  EXPECT_TRUE(part.contains({3, 4, 5}));
  EXPECT_EQ(part.center({3, 4, 5}), v.center({3, 4, 5}));
  Brick outside = b;
  outside.read_lower[0] = 1;
  EXPECT_THROW(brick_volume(v, outside), Input_error);
}

// Normal, μ and Ĥ_{L_h} of every surfel of the whole volume, by surfel.
struct Surfel_values {
  Vector_3 normal;
  double mu = 0, H = 0;
};
using Surfel_key = std::tuple<int, int, int, int, int>;
Surfel_key key_of(const Surfel& s) { return {s.voxel[0], s.voxel[1], s.voxel[2], s.axis, s.sign}; }

// The pipeline on a surface: II normals of radius R, μ, L_h at time t (explicit parameters, not
// the defaults, which depend on the whole shape), Ĥ_{L_h}; the values of the surfels `keep` says.
template <class Keep>
std::map<Surfel_key, Surfel_values> pipeline(Binary_volume<> volume, double R, double t, Keep keep) {
  Digital_surface surface(std::move(volume));
  estimate_normals(surface, Normal_estimator::ii, parameters::radius(R));
  const Heat_laplacian L(surface, parameters::t(t));
  auto H = surface.mesh().add_property_map<Face_index, double>("f:test_H", 0.0).first;
  estimate_heat_laplacian_mean_curvature(surface, L, H);
  const auto surfels = surface.surfel_map();
  const auto normals = surface.normal_map();
  const auto mu = surface.measure_map();
  std::map<Surfel_key, Surfel_values> values;
  for (Face_index f : surface.mesh().faces())
    if (keep(surfels[f])) values[key_of(surfels[f])] = {normals[f], mu[f], H[f]};
  return values;
}

// The largest differences between the bricks' values of their own surfels and the whole volume's.
struct Brick_differences {
  std::size_t owned = 0;  // surfels owned, over all bricks
  double normal = 0, mu = 0, H = 0;
};
Brick_differences bricked_against_whole(const Binary_volume<>& whole, const std::map<Surfel_key, Surfel_values>& reference,
                                        double R, double t, const std::array<int, 3>& halo) {
  Brick_differences d;
  for (const Brick& b : make_bricks(whole.lower(), whole.dims(), 24, halo)) {
    const auto part = pipeline(brick_volume(whole, b), R, t, [&](const Surfel& s) { return b.owns(s); });
    for (const auto& [key, v] : part) {
      const Surfel_values& w = reference.at(key);  // throws if a brick's surfel is not the whole's
      d.normal = std::max(d.normal, std::sqrt((v.normal - w.normal).squared_length()));
      d.mu = std::max(d.mu, std::abs(v.mu - w.mu));
      d.H = std::max(d.H, std::abs(v.H - w.H));
    }
    d.owned += part.size();
  }
  return d;
}

TEST(Bricks, NormalsMeasuresAndLhCurvatureOnBricksEqualTheWholeVolume) {
  const double R = 3, t = 0.5;  // voxel units (h = 1)
  const Binary_volume<> whole = gyroid_sheet(56, 28);
  const auto reference = pipeline(whole, R, t, [](const Surfel&) { return true; });
  double max_H = 0;
  for (const auto& [key, v] : reference) max_H = std::max(max_H, std::abs(v.H));

  // Bricks of 24 voxels (cutting walls and tunnels of the period-28 sheet) with the halo of R and ρ.
  const Brick_differences d = bricked_against_whole(whole, reference, R, t, brick_halo_voxels(R, t, whole.spacing()));
  EXPECT_EQ(d.owned, reference.size());  // every surfel owned once (keys are unique within a brick)
  EXPECT_EQ(d.normal, 0.0);              // the same voxels in the same order: the same bits
  EXPECT_EQ(d.mu, 0.0);
  EXPECT_LE(d.H, 1e-12 * max_H);         // L_h's sums over another lattice: rounding only

  // The checks can fail. A halo for the normals alone (R + 2 voxels) cuts L_h's kernel where its
  // weight is still e^(-5^2 / 4t) = 4e-6 of its peak (measured: Ĥ moves by 4e-4 of its largest
  // value, against 8e-14 with the full halo). A halo of 2 voxels cuts the II balls (radius 3):
  // the normals change (measured: by 0.22).
  const double short_H = bricked_against_whole(whole, reference, R, t, brick_halo_voxels(R, 0.0, whole.spacing())).H;
  const double short_normal = bricked_against_whole(whole, reference, R, t, {2, 2, 2}).normal;
  EXPECT_GT(short_H, 1e-8 * max_H);
  EXPECT_GT(short_normal, 1e-3);
  std::printf("%zu surfels; max |dH| / max |H|: %.3g with the halo, %.3g with R's alone; max |dn| with 2 voxels: %.3g\n",
              reference.size(), d.H / max_H, short_H / max_H, short_normal);
}

TEST(Slabs, SpanXAndYAndOwnRunsOfFacesCountedByLayer) {
  const Binary_volume<> whole = gyroid_sheet(40, 20);
  const Digital_surface surface(whole);
  const std::vector<std::size_t> layers = surfels_per_layer(whole);
  ASSERT_EQ(layers.size(), 40u);
  std::size_t total = 0;
  for (std::size_t n : layers) total += n;
  EXPECT_EQ(total, surface.number_of_surfels());  // counted without the surface, by inside voxel
  const std::vector<Brick> slabs = make_slabs(whole.lower(), whole.dims(), 7, 4);
  ASSERT_EQ(slabs.size(), 6u);  // ceil(40 / 7)
  std::size_t next = 0;
  for (std::size_t i = 0; i < slabs.size(); ++i) {
    const Brick& b = slabs[i];
    EXPECT_EQ(b.dims[0], 40);
    EXPECT_EQ(b.read_dims[1], 40);
    EXPECT_EQ(b.lower[2], int(7 * i));
    EXPECT_EQ(b.read_lower[2], std::max(0, int(7 * i) - 4));
    EXPECT_EQ(b.read_lower[2] + b.read_dims[2], std::min(40, b.lower[2] + b.dims[2] + 4));
    const Digital_surface part(brick_volume(whole, b));
    const auto [f0, f1] = slab_owned_faces(part, b);
    std::size_t expected = 0;
    for (int z = b.lower[2]; z < b.lower[2] + b.dims[2]; ++z) expected += layers[std::size_t(z)];
    EXPECT_EQ(f1 - f0, expected) << "slab " << i;
    // The owned run is the whole surface's next run, surfel for surfel.
    const auto mine = part.surfel_map();
    const auto theirs = surface.surfel_map();
    for (std::size_t f = f0; f < f1; ++f, ++next)
      ASSERT_TRUE(mine[Face_index(Surface_mesh::size_type(f))] == theirs[Face_index(Surface_mesh::size_type(next))]);
  }
  EXPECT_EQ(next, surface.number_of_surfels());
  EXPECT_THROW(slab_owned_faces(surface, make_bricks(whole.lower(), whole.dims(), 20, {2, 2, 0})[0]), Input_error);
  EXPECT_THROW(make_slabs(whole.lower(), whole.dims(), 0, 4), Input_error);
}

// The file of a surface written slab by slab, each slab's mesh carrying `value` (a function of
// the surfel alone) as a face property.
std::string file_contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class Value>
void add_value(Digital_surface& surface, Value value) {
  auto map = surface.mesh().add_property_map<Face_index, double>("f:value").first;
  const auto surfels = surface.surfel_map();
  for (Face_index f : surface.mesh().faces()) map[f] = value(surfels[f]);
}

TEST(SlabPly, SlabsWriteTheWholeSurfacesFileByte_for_byte) {
  const Binary_volume<> whole = gyroid_sheet(40, 20);
  auto value = [](const Surfel& s) { return s.voxel[0] + 100.0 * s.voxel[1] + 1e4 * s.voxel[2] + 0.25 * s.axis * s.sign; };
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("dlap_slab_ply_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Digital_surface surface(whole);
  add_value(surface, value);
  write_mesh((dir / "whole.ply").string(), surface.mesh(), false, "slab test");
  const std::string expected = file_contents((dir / "whole.ply").string());
  auto bricked = [&](int thickness, int halo) {
    const std::string path = (dir / ("slabs" + std::to_string(thickness) + "_" + std::to_string(halo) + ".ply")).string();
    Ply_slab_writer writer(path);
    for (const Brick& b : make_slabs(whole.lower(), whole.dims(), thickness, halo)) {
      Digital_surface part(brick_volume(whole, b));
      add_value(part, value);
      const auto [f0, f1] = slab_owned_faces(part, b);
      writer.append(Ply_slab_part(part.mesh(), f0, f1, "slab test", path));
    }
    EXPECT_FALSE(std::filesystem::exists(path));  // nothing before commit
    writer.commit();
    return file_contents(path);
  };
  for (int thickness : {1, 6, 17, 40}) EXPECT_TRUE(bricked(thickness, 3) == expected) << thickness << " layers";
  // The check can fail: without a halo the cuts add faces on the slabs' tops and bottoms.
  EXPECT_FALSE(bricked(6, 0) == expected);
  // Only the temporaries' folder holds the outputs: the scratch files are gone.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 6u);  // whole.ply and the five slab files
  std::filesystem::remove_all(dir);
}

TEST(SlabPly, HeaderParsingRefusesWhatItCannotAssemble) {
  const std::string quads = "ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
                            "property double z\nelement face 6\nproperty list uchar int vertex_indices\nproperty double value\nend_header\n";
  const Ply_slab_layout layout = parse_ply_slab_header(quads);
  EXPECT_EQ(layout.vertex_record, 24u);
  EXPECT_EQ(layout.face_record, 1u + 16u + 8u);
  EXPECT_EQ(layout.slab_vertices, 8u);
  std::string ascii = quads;
  ascii.replace(ascii.find("binary_little_endian"), 20, "ascii");
  EXPECT_THROW(parse_ply_slab_header(ascii), Error);
  std::string edges = quads;
  edges.replace(edges.find("end_header"), 10, "element edge 3\nproperty int vertex1\nend_header");
  EXPECT_THROW(parse_ply_slab_header(edges), Error);
  Ply_slab_writer empty((std::filesystem::temp_directory_path() / "dlap_never_written.ply").string());
  EXPECT_THROW(empty.commit(), Error);
}

}  // namespace
