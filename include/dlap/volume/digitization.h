/// \file
/// Gauss digitization (METHOD §1): D_h(M) = { z in Z^3 : h z in M } (or spacing ∘ z for
/// anisotropic voxels).
///
/// Works with any `Shape` that models the concept
///
///     Bounding_box bounding_box() const;          // a box containing M
///     bool contains(const Eigen::Vector3d&) const; // p in M (points on the boundary are inside);
///                                                 // must be safe to call from several threads
///
/// e.g. the implicit shapes of implicit_shapes.h and Mesh_shape of mesh_input.h.
#ifndef DLAP_DIGITIZATION_H
#define DLAP_DIGITIZATION_H

#include "dlap/support/parallel.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "dlap/volume/binary_volume.h"
#include "dlap/volume/bounding_box.h"
#include "dlap/support/errors.h"
#include "dlap/support/resources.h"

namespace dlap {

/// Options of gauss_digitize(); the defaults are what the experiments use.
struct Digitization_options {
  /// Empty voxels added around the box of the shape, so that its surface is closed.
  int margin = 1;
  /// Evaluate the shape on all cores (TBB). Turn off for a shape that is not thread-safe.
  bool parallel = true;
};

/// Lattice box [lower, lower + dims) covering `box` with voxels of sizes `spacing` (lattice
/// point z at spacing ∘ z) plus `margin` voxels on each side. Throws Input_error for a bad
/// spacing or box, Resource_error when the box has too many voxels.
template <class Storage = Byte_storage>
Binary_volume<Storage> make_empty_volume(const Bounding_box& box, const std::array<double, 3>& spacing, int margin = 1) {
  const bool cubes = spacing[0] == spacing[1] && spacing[1] == spacing[2];
  const std::string step = cubes ? "h = " + number_text(spacing[0])
                                 : "voxels " + number_text(spacing[0]) + " x " + number_text(spacing[1]) + " x " +
                                       number_text(spacing[2]);
  for (double h : spacing)
    if (!(h > 0.0) || !std::isfinite(h))
      throw Input_error((cubes ? "grid step h" : "a voxel size") + std::string(" must be a positive finite number (got ") +
                        number_text(h) + ")");
  if (!box.is_valid()) throw Input_error("the shape's bounding box is empty or not finite");
  if (margin < 0) throw Input_error("digitization margin must be >= 0");
  Lattice_point lower;
  std::array<int, 3> dims;
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = std::floor(box.min[a] / spacing[a]) - margin;
    const double hi = std::ceil(box.max[a] / spacing[a]) + margin;
    // A shape too wide for the step is a resource problem; a small shape far from the origin
    // (its lattice coordinates overflow) a bad input.
    if (!(hi - lo + 1 < 2e9))
      throw Resource_error("the grid of " + std::string(cubes ? "step " : "") + step + " has too many voxels along an axis");
    if (!(lo > -2e9 && hi < 2e9))
      throw Input_error("the shape lies beyond the lattice's range at " + step + " (coordinates up to " +
                        number_text(std::max(std::abs(box.min[a]), std::abs(box.max[a]))) +
                        "): move it nearer the origin or use a larger step");
    lower[a] = int(lo);
    dims[a] = int(hi - lo + 1);
    voxels *= double(dims[a]);
  }
  // Tell the user which step would fit the grid (voxels grow as h^-3) and the surface built
  // next (surfels as h^-2; as many as on the faces of the grid's box, as for a sphere or a
  // torus: more for a porous object), with what the process holds already.
  const double available = double(memory_limit_bytes()) - double(memory_in_use_bytes());
  const double grid = voxels * Storage::bytes_per_voxel;
  const double box_faces = 2.0 * (double(dims[0]) * double(dims[1]) + double(dims[1]) * double(dims[2]) +
                                  double(dims[0]) * double(dims[2]));
  const double surface = internal::surface_bytes_per_surfel * box_faces;
  double factor = available > 0 ? std::max(1.0, std::cbrt(grid / available)) : 1.0;
  while (available > 0 && factor < 1e9 && grid / (factor * factor * factor) + surface / (factor * factor) > available)
    factor *= 1.01;
  char hint[160];
  if (cubes)
    std::snprintf(hint, sizeof hint, "a step h >= %.3g would fit the grid and its surface", spacing[0] * factor);
  else
    std::snprintf(hint, sizeof hint, "voxels %.3g times larger would fit the grid and its surface", factor);
  check_memory(voxels * Storage::bytes_per_voxel,
               "digitizing at " + step + " (" + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                   std::to_string(dims[2]) + " voxels)",
               hint);
  return Binary_volume<Storage>(lower, dims, spacing);
}

/// Lattice box [lower, lower + dims) covering `box` at step h plus `margin` voxels on each side.
/// Throws Input_error for a bad h or box, Resource_error when the box has too many voxels.
template <class Storage = Byte_storage>
Binary_volume<Storage> make_empty_volume(const Bounding_box& box, double h, int margin = 1) {
  return make_empty_volume<Storage>(box, std::array<double, 3>{h, h, h}, margin);
}

/// Gauss digitization of `shape` with voxels of sizes `spacing`: voxel z is inside iff
/// shape.contains(spacing ∘ z). The result covers the shape's bounding box plus
/// options.margin empty voxels.
template <class Storage = Byte_storage, class Shape>
Binary_volume<Storage> gauss_digitize(const Shape& shape, const std::array<double, 3>& spacing,
                                      const Digitization_options& options = {}) {
  Binary_volume<Storage> volume = make_empty_volume<Storage>(shape.bounding_box(), spacing, options.margin);
  const std::size_t n = volume.size();
  // Chunks are multiples of the storage's write granularity so that threads never share a word.
  const std::size_t chunk = std::size_t(64) * 1024;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  auto digitize_chunks = [&](std::size_t first, std::size_t last) {
    for (std::size_t c = first; c < last; ++c) {
      const std::size_t begin = c * chunk, end = std::min(n, begin + chunk);
      Lattice_point z = volume.point(begin);
      const Lattice_point lo = volume.lower(), hi = volume.upper();
      for (std::size_t i = begin; i < end; ++i) {
        volume.set_at(i, shape.contains(Eigen::Vector3d(spacing[0] * z[0], spacing[1] * z[1], spacing[2] * z[2])));
        if (++z[0] > hi[0]) {
          z[0] = lo[0];
          if (++z[1] > hi[1]) {
            z[1] = lo[1];
            ++z[2];
          }
        }
      }
    }
  };
  static_assert(std::size_t(64) * 1024 % Storage::write_granularity == 0, "chunk must align with storage words");
  if (options.parallel)
    internal::parallel_for_ranges(chunks, 1, [&](std::size_t begin, std::size_t end) { digitize_chunks(begin, end); });
  else
    digitize_chunks(0, chunks);
  return volume;
}

/// Gauss digitization of `shape` at step h: voxel z is inside iff shape.contains(h z).
/// The result covers the shape's bounding box plus options.margin empty voxels.
template <class Storage = Byte_storage, class Shape>
Binary_volume<Storage> gauss_digitize(const Shape& shape, double h, const Digitization_options& options = {}) {
  return gauss_digitize<Storage>(shape, std::array<double, 3>{h, h, h}, options);
}

}  // namespace dlap

#endif
