// Bricks with halos: see include/dlap/volume/bricks.h.
#include "dlap/volume/bricks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dlap/operators/point_heat_laplacian.h"
#include "dlap/support/errors.h"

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
