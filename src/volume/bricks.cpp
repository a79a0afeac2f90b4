// Bricks with halos: see include/dlap/volume/bricks.h.
#include "dlap/volume/bricks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dlap/operators/point_heat_laplacian.h"
#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"

namespace dlap {

std::vector<Brick> make_bricks(const Lattice_point& lower, const std::array<int, 3>& dims, int brick,
                               const std::array<int, 3>& halo) {
  if (brick < 1) throw Input_error("bricks: the brick size must be at least one voxel (got " + std::to_string(brick) + ")");
  for (std::size_t a = 0; a < 3; ++a) {
    if (dims[a] < 1) throw Input_error("bricks: the volume's dimensions must be positive");
    if (halo[a] < 0) throw Input_error("bricks: the halo cannot be negative");
  }
  std::array<int, 3> count{};
  for (std::size_t a = 0; a < 3; ++a) count[a] = (dims[a] + brick - 1) / brick;
  std::vector<Brick> bricks;
  bricks.reserve(std::size_t(count[0]) * std::size_t(count[1]) * std::size_t(count[2]));
  for (int k = 0; k < count[2]; ++k)
    for (int j = 0; j < count[1]; ++j)
      for (int i = 0; i < count[0]; ++i) {
        Brick b;
        const std::array<int, 3> cell{i, j, k};
        for (std::size_t a = 0; a < 3; ++a) {
          const int first = cell[a] * brick, last = std::min(dims[a], first + brick);  // relative to lower
          b.lower[a] = lower[a] + first;
          b.dims[a] = last - first;
          const int read_first = std::max(0, first - halo[a]), read_last = std::min(dims[a], last + halo[a]);
          b.read_lower[a] = lower[a] + read_first;
          b.read_dims[a] = read_last - read_first;
        }
        bricks.push_back(b);
      }
  return bricks;
}

std::vector<Brick> make_slabs(const Lattice_point& lower, const std::array<int, 3>& dims, int thickness, int halo) {
  if (thickness < 1) throw Input_error("slabs: the slab thickness must be at least one voxel (got " + std::to_string(thickness) + ")");
  if (halo < 0) throw Input_error("slabs: the halo cannot be negative");
  if (dims[2] < 1) throw Input_error("slabs: the volume's dimensions must be positive");
  std::vector<Brick> slabs;
  for (int first = 0; first < dims[2]; first += thickness) {
    const std::vector<Brick> one = make_bricks(Lattice_point{lower[0], lower[1], lower[2] + first},
                                               {dims[0], dims[1], std::min(thickness, dims[2] - first)},
                                               std::max({dims[0], dims[1], thickness}), {0, 0, 0});
    Brick b = one.front();
    const int read_first = std::max(0, first - halo), read_last = std::min(dims[2], first + b.dims[2] + halo);
    b.read_lower[2] = lower[2] + read_first;
    b.read_dims[2] = read_last - read_first;
    slabs.push_back(b);
  }
  return slabs;
}

std::pair<std::size_t, std::size_t> slab_owned_faces(const Digital_surface& surface, const Brick& slab) {
  if (slab.lower[0] != slab.read_lower[0] || slab.lower[1] != slab.read_lower[1] || slab.dims[0] != slab.read_dims[0] ||
      slab.dims[1] != slab.read_dims[1])
    throw Input_error("slab_owned_faces: the brick does not span its read box's x and y");
  const auto surfels = surface.surfel_map();
  const std::size_t n = surface.number_of_surfels();
  // Faces are sorted by inside voxel, z slowest: the owned ones are those from the first with
  // z >= lower to the first with z >= lower + dims.
  auto first_at = [&](int z) {
    std::size_t lo = 0, hi = n;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (surfels[Face_index(Surface_mesh::size_type(mid))].voxel[2] < z) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  return {first_at(slab.lower[2]), first_at(slab.lower[2] + slab.dims[2])};
}

std::vector<std::size_t> surfels_per_layer(const Binary_volume<>& volume) {
  const Lattice_point lo = volume.lower();
  const std::array<int, 3> d = volume.dims();
  std::vector<std::size_t> counts(std::size_t(d[2]), 0);
  internal::parallel_for_each_index(std::size_t(d[2]), [&](std::size_t k) {
    std::size_t count = 0;
    Lattice_point z{0, 0, lo[2] + int(k)};
    for (z[1] = lo[1]; z[1] < lo[1] + d[1]; ++z[1])
      for (z[0] = lo[0]; z[0] < lo[0] + d[0]; ++z[0]) {
        if (!volume.contains(z)) continue;
        for (std::size_t a = 0; a < 3; ++a)
          for (int s : {-1, 1}) {
            Lattice_point y = z;
            y[a] += s;
            count += volume.contains(y) ? 0 : 1;
          }
      }
    counts[k] = count;
  });
  return counts;
}

std::vector<std::size_t> voxels_per_layer(const Binary_volume<>& volume) {
  const std::array<int, 3> d = volume.dims();
  const std::size_t plane = std::size_t(d[0]) * std::size_t(d[1]);
  std::vector<std::size_t> counts(std::size_t(d[2]), 0);
  internal::parallel_for_each_index(std::size_t(d[2]), [&](std::size_t k) {
    std::size_t count = 0;
    for (std::size_t i = k * plane; i < (k + 1) * plane; ++i) count += volume.at(i) ? 1 : 0;
    counts[k] = count;
  });
  return counts;
}

std::array<int, 3> brick_halo_voxels(double ii_radius, double t, const std::array<double, 3>& spacing, double epsilon) {
  if (!(ii_radius >= 0) || !std::isfinite(ii_radius)) throw Input_error("brick halo: the II radius must be finite and >= 0");
  if (!(t >= 0) || !std::isfinite(t)) throw Input_error("brick halo: t must be finite and >= 0");
  const double reach = ii_radius + (t > 0 ? heat_kernel_cutoff(t, epsilon) : 0.0);
  std::array<int, 3> halo{};
  for (std::size_t a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0) || !std::isfinite(spacing[a])) throw Input_error("brick halo: the spacing must be positive and finite");
    const double voxels = std::ceil(reach / spacing[a]) + 2.0;
    if (voxels > 1e9) throw Input_error("brick halo: the reach " + number_text(reach) + " is too large for the voxel size");
    halo[a] = int(voxels);
  }
  return halo;
}

Binary_volume<> brick_volume(const Binary_volume<>& volume, const Brick& brick) {
  const Lattice_point lo = volume.lower(), hi = volume.upper();
  for (std::size_t a = 0; a < 3; ++a)
    if (brick.read_dims[a] < 1 || brick.read_lower[a] < lo[a] || brick.read_lower[a] + brick.read_dims[a] - 1 > hi[a])
      throw Input_error("brick_volume: the brick's read box is not inside the volume");
  Binary_volume<> part(brick.read_lower, brick.read_dims, volume.spacing(), volume.origin());
  Lattice_point z{};
  for (z[2] = brick.read_lower[2]; z[2] < brick.read_lower[2] + brick.read_dims[2]; ++z[2])
    for (z[1] = brick.read_lower[1]; z[1] < brick.read_lower[1] + brick.read_dims[1]; ++z[1])
      for (z[0] = brick.read_lower[0]; z[0] < brick.read_lower[0] + brick.read_dims[0]; ++z[0])
        if (volume.contains(z)) part.set(z, true);
  return part;
}

}  // namespace dlap
