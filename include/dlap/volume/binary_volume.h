/// \file
/// A binary voxel volume: the set D_h(M) of METHOD §1 restricted to a box of the lattice.
///
/// Lattice point z (integer coordinates) is the voxel centred at `origin + h z`, a cube of
/// side h; or, for anisotropic voxels (images), at `origin + spacing ∘ z` (component-wise), a
/// box of sides spacing[0] x spacing[1] x spacing[2]. The volume stores a box
/// [lower, lower + dims) of the lattice; every voxel outside the box is outside the object. Storage is one byte per voxel (Byte_storage, the default,
/// fast and safe to write in parallel) or one bit per voxel (Bit_storage, 8 times smaller).
#ifndef DLAP_BINARY_VOLUME_H
#define DLAP_BINARY_VOLUME_H

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dlap/support/errors.h"
#include "dlap/support/resources.h"

namespace dlap {

/// Integer coordinates of a voxel (a point of Z^3).
using Lattice_point = std::array<int, 3>;

/// One byte per voxel. Distinct voxels can be written from distinct threads.
class Byte_storage {
 public:
  /// Memory used per voxel.
  static constexpr double bytes_per_voxel = 1.0;
  /// Storage for n voxels, all outside.
  void allocate(std::size_t n) { data_.assign(n, 0); }
  /// Whether voxel i is inside.
  bool get(std::size_t i) const { return data_[i] != 0; }
  /// Marks voxel i inside or outside.
  void set(std::size_t i, bool value) { data_[i] = value ? 1 : 0; }
  /// Voxels whose writes never touch the same memory word; parallel writers split on it.
  static constexpr std::size_t write_granularity = 1;

 private:
  std::vector<std::uint8_t> data_;
};

/// One bit per voxel. Parallel writers must write whole 64-voxel words (write_granularity).
class Bit_storage {
 public:
  /// Memory used per voxel.
  static constexpr double bytes_per_voxel = 1.0 / 8.0;
  /// Storage for n voxels, all outside.
  void allocate(std::size_t n) { words_.assign((n + 63) / 64, 0); }
  /// Whether voxel i is inside.
  bool get(std::size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1u; }
  /// Marks voxel i inside or outside (not thread-safe within a 64-voxel word).
  void set(std::size_t i, bool value) {
    const std::uint64_t bit = std::uint64_t(1) << (i & 63);
    if (value)
      words_[i >> 6] |= bit;
    else
      words_[i >> 6] &= ~bit;
  }
  /// Voxels whose writes never touch the same memory word; parallel writers split on it.
  static constexpr std::size_t write_granularity = 64;

 private:
  std::vector<std::uint64_t> words_;
};

/// A box of the lattice with an inside/outside bit per voxel.
template <class Storage = Byte_storage>
class Binary_volume {
 public:
  /// The storage policy (Byte_storage or Bit_storage).
  using Storage_type = Storage;

  Binary_volume() = default;

  /// An empty (all outside) volume. Throws Input_error for a non-positive or non-finite h or
  /// a non-positive dimension, Resource_error when the storage would exceed the memory limit.
  Binary_volume(const Lattice_point& lower, const std::array<int, 3>& dims, double h,
                const std::array<double, 3>& origin = {0.0, 0.0, 0.0})
      : Binary_volume(lower, dims, std::array<double, 3>{h, h, h}, origin) {}

  /// An empty volume of anisotropic voxels: voxel z is centred at origin + spacing ∘ z.
  Binary_volume(const Lattice_point& lower, const std::array<int, 3>& dims, const std::array<double, 3>& spacing,
                const std::array<double, 3>& origin = {0.0, 0.0, 0.0})
      : lower_(lower), dims_(dims), spacing_(spacing), origin_(origin) {
    check_spacing(spacing);
    for (int a = 0; a < 3; ++a) {
      if (dims[a] <= 0) throw Input_error("volume dimensions must be positive");
      if (!std::isfinite(origin[a])) throw Input_error("volume origin must be finite");
    }
    check_memory(memory_bytes(dims), "a binary volume of " + std::to_string(dims[0]) + " x " +
                                         std::to_string(dims[1]) + " x " + std::to_string(dims[2]) +
                                         " voxels");
    storage_.allocate(size());
  }

  /// Bytes the storage of a volume of these dimensions needs.
  static double memory_bytes(const std::array<int, 3>& dims) {
    return double(dims[0]) * double(dims[1]) * double(dims[2]) * Storage::bytes_per_voxel;
  }

  /// First lattice point of the box.
  const Lattice_point& lower() const { return lower_; }
  /// Last lattice point of the box (inclusive).
  Lattice_point upper() const {
    return {lower_[0] + dims_[0] - 1, lower_[1] + dims_[1] - 1, lower_[2] + dims_[2] - 1};
  }
  /// Number of voxels of the box along x, y, z.
  const std::array<int, 3>& dims() const { return dims_; }
  /// Grid step h of cubic voxels. Throws Input_error for anisotropic ones (see spacing()).
  double h() const {
    if (!is_isotropic())
      throw Input_error("anisotropic voxels (" + number_text(spacing_[0]) + " x " + number_text(spacing_[1]) + " x " +
                        number_text(spacing_[2]) + ") have no single grid step h");
    return spacing_[0];
  }
  /// Voxel size along x, y, z (all h for cubic voxels).
  const std::array<double, 3>& spacing() const { return spacing_; }
  /// True when the voxels are cubes (the three sizes are equal).
  bool is_isotropic() const { return spacing_[0] == spacing_[1] && spacing_[1] == spacing_[2]; }
  /// World position of the centre of lattice point (0, 0, 0).
  const std::array<double, 3>& origin() const { return origin_; }
  /// Number of voxels of the box.
  std::size_t size() const { return std::size_t(dims_[0]) * std::size_t(dims_[1]) * std::size_t(dims_[2]); }

  /// True when z is in the box.
  bool in_box(const Lattice_point& z) const {
    for (int a = 0; a < 3; ++a)
      if (z[a] < lower_[a] || z[a] >= lower_[a] + dims_[a]) return false;
    return true;
  }
  /// Linear index of a lattice point of the box (x fastest).
  std::size_t index(const Lattice_point& z) const {
    return std::size_t(z[0] - lower_[0]) +
           std::size_t(dims_[0]) * (std::size_t(z[1] - lower_[1]) + std::size_t(dims_[1]) * std::size_t(z[2] - lower_[2]));
  }
  /// Lattice point of a linear index (the inverse of index()).
  Lattice_point point(std::size_t index) const {
    const std::size_t nx = std::size_t(dims_[0]), ny = std::size_t(dims_[1]);
    return {lower_[0] + int(index % nx), lower_[1] + int((index / nx) % ny), lower_[2] + int(index / (nx * ny))};
  }

  /// True when z is in the box and inside the object.
  bool contains(const Lattice_point& z) const { return in_box(z) && storage_.get(index(z)); }
  /// Whether the voxel of linear index `index` is inside.
  bool at(std::size_t index) const { return storage_.get(index); }
  /// Marks the voxel z (which must be in the box) inside or outside.
  void set(const Lattice_point& z, bool inside) { storage_.set(index(z), inside); }
  /// Marks the voxel of linear index `index` inside or outside.
  void set_at(std::size_t index, bool inside) { storage_.set(index, inside); }

  /// Centre `origin + spacing ∘ z` of the voxel z (`origin + h z` for cubes).
  std::array<double, 3> center(const Lattice_point& z) const {
    return {origin_[0] + spacing_[0] * z[0], origin_[1] + spacing_[1] * z[1], origin_[2] + spacing_[2] * z[2]};
  }

  /// Number of inside voxels.
  std::size_t count() const {
    std::size_t n = 0;
    for (std::size_t i = 0, end = size(); i < end; ++i) n += storage_.get(i) ? 1 : 0;
    return n;
  }

  /// Changes the geometry (not the voxels): voxel z is then centred at `origin + h z`.
  /// Used to put an image read in voxel units at its physical scale.
  void set_geometry(double h, const std::array<double, 3>& origin = {0.0, 0.0, 0.0}) {
    set_geometry(std::array<double, 3>{h, h, h}, origin);
  }
  /// Changes the geometry to anisotropic voxels centred at `origin + spacing ∘ z`.
  void set_geometry(const std::array<double, 3>& spacing, const std::array<double, 3>& origin) {
    check_spacing(spacing);
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(origin[a])) throw Input_error("volume origin must be finite");
    spacing_ = spacing;
    origin_ = origin;
  }

  /// The voxel storage.
  Storage& storage() { return storage_; }
  /// The voxel storage.
  const Storage& storage() const { return storage_; }

 private:
  static void check_spacing(const std::array<double, 3>& spacing) {
    for (double s : spacing)
      if (!(s > 0.0) || !std::isfinite(s))
        throw Input_error(spacing[0] == spacing[1] && spacing[1] == spacing[2]
                              ? "grid step h must be a positive finite number (got " + std::to_string(s) + ")"
                              : "voxel sizes must be positive finite numbers (got " + std::to_string(s) + ")");
  }

  Lattice_point lower_{0, 0, 0};
  std::array<int, 3> dims_{0, 0, 0};
  std::array<double, 3> spacing_{1.0, 1.0, 1.0};
  std::array<double, 3> origin_{0.0, 0.0, 0.0};
  Storage storage_;
};

/// A binary volume with one bit per voxel.
using Bit_volume = Binary_volume<Bit_storage>;

}  // namespace dlap

#endif
