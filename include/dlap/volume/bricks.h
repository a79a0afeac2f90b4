/// \file
/// Bricks with halos (issue #20, item 1): a volume cut into boxes that can be computed one at a
/// time, or on different processes, with the results of the whole volume.
///
/// Every estimator of the curvature pipeline is local: an II normal reads the voxels within its
/// radius R of the surfel, μ(s) only s's normal, and L_h (hence Ĥ_{L_h}) the surfels within its
/// reach ρ = sqrt(4 t ln(1/ε)) and their measures (so the voxels within ρ + R). A brick owns a
/// box of voxels and reads that box grown by a halo of at least (R + ρ) / spacing + 2 voxels per
/// axis (brick_halo_voxels): its digital surface then holds, around every surfel it owns, the same
/// voxels and surfels as the whole volume's, and the surfels its cut adds (on the faces of the read
/// box, where the volume outside is taken as empty) lie beyond every reach. So an owned surfel
/// gets the whole volume's normal, μ and Ĥ_{L_h}: the same bits for the normals and μ, and Ĥ to
/// rounding (L_h's sums run over a different lattice; weights beyond ρ, all below ε, are dropped).
///
/// Ownership is by the surfel's inside voxel (Surfel::voxel): the owned boxes tile the volume, so
/// every surfel of the whole volume is owned by exactly one brick, and numbering needs no
/// communication. Parameters that the defaults derive from the whole shape (the length scale
/// L = 3V/A of scale_rules.h) must be taken from the whole volume and given to every brick: a
/// brick's own L differs.
#ifndef DLAP_VOLUME_BRICKS_H
#define DLAP_VOLUME_BRICKS_H

#include <array>
#include <utility>
#include <vector>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/binary_volume.h"

namespace dlap {

/// A brick: the box of voxels it owns and the box it reads (the owned box grown by the halo,
/// clipped to the volume's box).
struct Brick {
  Lattice_point lower{0, 0, 0};        ///< first owned voxel
  std::array<int, 3> dims{0, 0, 0};    ///< owned voxels along x, y, z
  Lattice_point read_lower{0, 0, 0};   ///< first voxel read
  std::array<int, 3> read_dims{0, 0, 0};  ///< voxels read along x, y, z

  /// True when `voxel` is in the owned box.
  bool owns(const Lattice_point& voxel) const {
    for (std::size_t a = 0; a < 3; ++a)
      if (voxel[a] < lower[a] || voxel[a] >= lower[a] + dims[a]) return false;
    return true;
  }
  /// True when the brick owns the surfel: its inside voxel is in the owned box.
  bool owns(const Surfel& s) const { return owns(s.voxel); }
};

/// The bricks of the box [lower, lower + dims): owned boxes of `brick` voxels a side (the last of
/// each axis smaller), x fastest, then y, then z, each read with `halo` more voxels per axis on
/// every side, clipped to the box. Throws Input_error for a non-positive dimension or brick size
/// or a negative halo.
std::vector<Brick> make_bricks(const Lattice_point& lower, const std::array<int, 3>& dims, int brick,
                               const std::array<int, 3>& halo);

/// Slabs: the bricks of the box [lower, lower + dims) that span its x and y, `thickness` voxel
/// layers each along z (the last one thinner), read with `halo` more layers below and above.
/// A slab's owned surfels are a run of the whole surface's faces, in the same order (faces are
/// numbered by inside voxel, z slowest): slab_owned_faces(). Throws as make_bricks.
std::vector<Brick> make_slabs(const Lattice_point& lower, const std::array<int, 3>& dims, int thickness, int halo);

/// The faces [first, second) of `surface` (built from brick_volume(volume, slab)) that the slab
/// owns. Throws Input_error when `slab` does not span its read box's x and y (not a slab).
std::pair<std::size_t, std::size_t> slab_owned_faces(const Digital_surface& surface, const Brick& slab);

/// The surfels of each layer z of voxels (z = lower[2] + i), counted by their inside voxel
/// without building the surface: what a slab of those layers will own.
std::vector<std::size_t> surfels_per_layer(const Binary_volume<>& volume);

/// The inside voxels of each layer z of voxels: a slab's read box cut below layer z adds that
/// many surfels (the cut's face), beyond those of surfels_per_layer.
std::vector<std::size_t> voxels_per_layer(const Binary_volume<>& volume);

/// The halo, in voxels per axis, that makes a brick's II normals (radius `ii_radius`), measures
/// and L_h at time `t` (reach heat_kernel_cutoff(t, epsilon)) those of the whole volume:
/// ceil((R + ρ) / spacing_a) + 2 (one voxel for the surfels' own extent, one for the faces the cut
/// adds). Lengths in the units of `spacing`; t in those units squared; t = 0 for normals alone.
/// Throws Input_error for a negative or non-finite radius or t, or a non-positive spacing.
std::array<int, 3> brick_halo_voxels(double ii_radius, double t, const std::array<double, 3>& spacing,
                                     double epsilon = 1e-16);

/// The voxels of `volume` in the brick's read box, with the volume's geometry (the same lattice
/// coordinates, origin and spacing: a voxel has the same centre in both). Throws Input_error
/// when the read box is not inside the volume's box.
Binary_volume<> brick_volume(const Binary_volume<>& volume, const Brick& brick);

}  // namespace dlap

#endif
