/// \file
/// Anisotropic voxels made cubic: the voxel set of an image with voxel sizes sx, sy, sz,
/// resampled on a lattice of cubes of side h by linear interpolation of its indicator.
///
/// dlap's digital surfaces need cubic voxels (one h). Until the anisotropic lattice is in the
/// mathematics (issue #17 item 3), an image with voxels of 0.5 x 0.5 x 1 mm is resampled: the
/// indicator function of the object (1 inside, 0 outside) is interpolated trilinearly at the
/// centres of the cubes, and a cube is inside when the interpolated value is at least 1/2. On
/// each grid line the boundary then lies halfway between an inside and an outside sample: a
/// piecewise linear surface through the file's voxels, which the digital surface then follows
/// at the finer step. This is a fallback the caller reports, not the method of the article.
#ifndef DLAP_RESAMPLING_H
#define DLAP_RESAMPLING_H

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "dlap/support/errors.h"
#include "dlap/support/parallel.h"
#include "dlap/volume/binary_volume.h"

namespace dlap {

/// The cubes of side `h` whose centres lie in the box of voxel centres of `source`, whose
/// voxel z is centred at origin + (spacing[0] z[0], spacing[1] z[1], spacing[2] z[2]) (the
/// source's own h and origin are ignored; lower must be (0, 0, 0)). The result has step h, the
/// same origin, and its voxel (0, 0, 0) at the source's. Throws Input_error for a bad spacing
/// or h, Resource_error when the result would exceed the memory limit.
template <class Storage>
Binary_volume<Storage> resample_to_cubes(const Binary_volume<Storage>& source, const std::array<double, 3>& spacing,
                                         double h, const std::array<double, 3>& origin) {
  if (!(h > 0) || !std::isfinite(h)) throw Input_error("resample_to_cubes: the cube side must be positive and finite");
  for (double s : spacing)
    if (!(s > 0) || !std::isfinite(s)) throw Input_error("resample_to_cubes: voxel sizes must be positive and finite");
  if (source.lower() != Lattice_point{0, 0, 0}) throw Input_error("resample_to_cubes: the source must start at (0, 0, 0)");
  const std::array<int, 3>& n = source.dims();
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    // The last cube centre at or before the last voxel centre (a tiny tolerance keeps an exact
    // multiple from being lost to rounding).
    const double cubes = std::floor(double(n[a] - 1) * spacing[a] / h * (1 + 1e-12)) + 1;
    if (cubes > 2e9) throw Resource_error("resample_to_cubes: more than 2^31 cubes along an axis");
    dims[a] = int(cubes);
  }
  Binary_volume<Storage> out({0, 0, 0}, dims, h, origin);
  const std::size_t nx = std::size_t(dims[0]), ny = std::size_t(dims[1]);
  // Along each axis, cube i samples the source between voxels lo and lo + 1 with weight w of
  // the upper one (both clamped to the box).
  struct Tap {
    int lo, hi;
    double w;
  };
  std::array<std::vector<Tap>, 3> taps;
  for (int a = 0; a < 3; ++a) {
    taps[a].resize(std::size_t(dims[a]));
    for (int i = 0; i < dims[a]; ++i) {
      const double u = std::min(double(i) * h / spacing[a], double(n[a] - 1));
      const int lo = int(std::floor(u));
      taps[a][std::size_t(i)] = {lo, std::min(lo + 1, n[a] - 1), u - lo};
    }
  }
  const auto in = [&](int x, int y, int z) { return source.contains({x, y, z}) ? 1.0 : 0.0; };
  const auto slice = [&](std::size_t k) {
    const Tap tz = taps[2][k];
    for (std::size_t j = 0; j < ny; ++j) {
      const Tap ty = taps[1][j];
      for (std::size_t i = 0; i < nx; ++i) {
        const Tap tx = taps[0][i];
        double v = 0;
        for (int c = 0; c < 8; ++c) {
          const double wx = c & 1 ? tx.w : 1 - tx.w, wy = c & 2 ? ty.w : 1 - ty.w, wz = c & 4 ? tz.w : 1 - tz.w;
          const double w = wx * wy * wz;
          if (w > 0) v += w * in(c & 1 ? tx.hi : tx.lo, c & 2 ? ty.hi : ty.lo, c & 4 ? tz.hi : tz.lo);
        }
        if (v >= 0.5) out.set_at(i + nx * (j + ny * k), true);
      }
    }
  };
  if constexpr (Storage::write_granularity == 1) {
    internal::parallel_for_each_index(std::size_t(dims[2]), slice);
  } else {  // slices of bits may share a word: one thread
    for (std::size_t k = 0; k < std::size_t(dims[2]); ++k) slice(k);
  }
  return out;
}

}  // namespace dlap

#endif
