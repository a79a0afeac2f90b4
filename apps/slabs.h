// Surfaces computed in slabs (dlap/volume/bricks.h, dlap/io/slab_ply.h): the --brick flag and
// the plan of slabs, chosen from the memory limit when the whole surface would not fit.
#ifndef DLAP_APPS_SLABS_H
#define DLAP_APPS_SLABS_H

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "dlap/volume/binary_volume.h"
#include "dlap/volume/bricks.h"
#include "dlap/support/progress.h"
#include "inputs.h"

namespace dlap::cli {

/// Peak bytes a surfel of a slab takes while `estimator` computes its curvature (the surface,
/// normals, μ, the estimator's own arrays, the output's records), with --kernel-coherence
/// `coherence` for lh (auto: as on, since the first slab may choose it). Measured as peak RSS
/// over surfels of whole runs (doc/benchmarks.md, "Slabs"), rounded up.
double slab_bytes_per_surfel(const std::string& estimator, const std::string& coherence);

/// --brick auto refuses slabs whose halos would make the work (the surfels of every slab with
/// its halo) more than this many times the surface's.
constexpr double max_slab_work = 4.0;

/// The slabs a command computes, or none (the whole volume at once).
struct Slab_plan {
  std::vector<Brick> slabs;          ///< in order of z; empty: the whole volume at once
  int layers = 0;                    ///< voxel layers of the volume (z)
  int thickness = 0;                 ///< voxel layers a slab owns
  int halo = 0;                      ///< voxel layers read below and above
  std::size_t surfels = 0;           ///< surfels of the whole surface
  std::size_t voxels = 0;            ///< inside voxels of the whole volume
  std::size_t largest_read = 0;      ///< surfels of the largest slab with its halo
  double extent = 0;                 ///< largest side of the inside voxels' bounding box
  std::string reading;               ///< where the slabs' voxels come from
  double memory_left = 0;            ///< bytes the limit left when planned
  double bytes_per_surfel = 0;       ///< the peak model
  std::string reason;                ///< why slabs (or why not)
};

/// Where the slabs' voxels come from: the whole volume in memory, or the image file, read box by
/// box (each slab reads its own box; the whole image is never held).
class Slab_source {
 public:
  explicit Slab_source(const Binary_volume<>& whole) : whole_(&whole) {}
  explicit Slab_source(const Image_boxes& image) : image_(&image) {}
  Lattice_point lower() const;
  std::array<int, 3> dims() const;
  /// A voxel of the volume (its geometry: spacing, origin).
  const Binary_volume<>& geometry() const { return whole_ ? *whole_ : image_->first.volume; }
  /// The voxels of the slab's read box, at the volume's geometry.
  Binary_volume<> read(const Brick& slab) const;
  /// The voxels are read from the file, box by box.
  bool from_file() const { return image_ != nullptr; }
  /// Where the slabs' voxels come from (for the file: how the last box was read).
  std::string reading() const;
  /// The image read box by box (nullptr: the volume in memory).
  const Image_boxes* image() const { return image_; }
  /// The whole volume in memory (nullptr: read from the file).
  const Binary_volume<>* whole() const { return whole_; }

 private:
  const Binary_volume<>* whole_ = nullptr;
  const Image_boxes* image_ = nullptr;
};

/// The surfels and inside voxels of each voxel layer z (surfels_per_layer, voxels_per_layer), and
/// the extent of the inside voxels.
struct Layer_counts {
  std::vector<std::size_t> surfels, voxels;
  double extent = 0;  ///< largest side of the inside voxels' bounding box (the volume's length unit)
  Layer_counts() = default;
  /// Counted in the volume in memory.
  explicit Layer_counts(const Binary_volume<>& volume);
  /// Counted in the image's file, read in boxes of a few layers in turn (memory: one box).
  static Layer_counts of_image(const Image_boxes& image, const Progress& progress);
  /// Surfels of the whole surface.
  std::size_t total_surfels() const;
  /// Inside voxels of the whole volume.
  std::size_t total_voxels() const;
  /// As text (sent from rank 0 to the other ranks), and back.
  std::string text() const;
  static Layer_counts from_text(const std::string& text);
};

/// The counts of `source` (Layer_counts of the volume, or of_image).
Layer_counts count_layers(const Slab_source& source, const Progress& progress);

/// Adds --brick (group "Memory") to `command`.
void add_brick_option(CLI::App& command, std::string& brick);

/// Adds a --brick to `command` that is refused whatever its value, with `why` (a command whose
/// computation needs the whole surface): a clear error rather than an unknown flag.
void add_brick_refusal(CLI::App& command, const std::string& why);

/// The plan for `brick` ("auto": slabs only when the whole surface would not fit the memory
/// left; "off": never; N: slabs of N voxel layers) with a halo of `halo` layers, a surfel
/// taking `bytes_per_surfel` at the peak. Throws Input_error for another value, Resource_error
/// when even one layer with its halo does not fit, or (auto) when the slabs that fit would
/// compute more than max_slab_work times the surface.
/// With a source read from the file, the whole surface fits when it fits with the whole volume.
Slab_plan plan_slabs(const Slab_source& source, const Layer_counts& counts, const std::string& brick, int halo,
                     double bytes_per_surfel);

/// True when the whole surface fits the memory left even at its largest possible size (6 surfels
/// an inside voxel; for a source read from the file, every face of the image's lattice and the
/// whole volume): --brick auto then needs no count of the layers.
bool whole_surface_surely_fits(const Slab_source& source, double bytes_per_surfel);

/// Records the plan in a summary: "slabs" (count), "volume_layers", "slab_layers", "slab_halo_layers",
/// "largest_slab_surfels", "slab_reason" and "slab_voxels" (where the slabs' voxels come from).
void report_slab_plan(nlohmann::json& summary, const Slab_plan& plan);

}  // namespace dlap::cli

#endif
