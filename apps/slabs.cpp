#include "slabs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "dlap/support/errors.h"
#include "dlap/support/resources.h"

namespace dlap::cli {
namespace {

// The surfels each slab of `thickness` layers reads with its halo: its layers' own (prefix[k]: the
// surfels of the layers before k) and the faces its cuts add (the inside voxels of its first and
// last layers read, unless at the volume's ends).
std::vector<std::size_t> slab_reads(const std::vector<std::size_t>& prefix, const std::vector<std::size_t>& voxels,
                                    int thickness, int halo) {
  const int layers = int(prefix.size()) - 1;
  std::vector<std::size_t> reads;
  for (int first = 0; first < layers; first += thickness) {
    const int lo = std::max(0, first - halo), hi = std::min(layers, first + thickness + halo);
    const std::size_t cuts = (lo > 0 ? voxels[std::size_t(lo)] : 0) + (hi < layers ? voxels[std::size_t(hi - 1)] : 0);
    reads.push_back(prefix[std::size_t(hi)] - prefix[std::size_t(lo)] + cuts);
  }
  return reads;
}

// The largest of slab_reads: the slab that sets the memory.
std::size_t largest_read(const std::vector<std::size_t>& prefix, const std::vector<std::size_t>& voxels, int thickness,
                         int halo) {
  const std::vector<std::size_t> reads = slab_reads(prefix, voxels, thickness, halo);
  return *std::max_element(reads.begin(), reads.end());
}

// L_h's group of Y planes takes at least 64 MiB, or a quarter of the limit (heat_laplacian.cpp).
double plane_buffer_bytes() { return std::min(64.0 * 1024 * 1024, 0.25 * double(memory_limit_bytes())); }

}  // namespace

double slab_bytes_per_surfel(const std::string& estimator, const std::string& coherence) {
  // Peak RSS / surfels of whole `dlap curvature` runs on gyroid sheets of 0.34e6 and 1.3e6
  // surfels and a torus of 0.23e6 (local kernels): lh 354 / 324 B (coherence off), 532 / 458 B
  // (on); ii 329 B. icnc at local scales: 484, 508 and 498 B on the Goursat surface (0.24e6),
  // a torus (0.15e6) and the unit sphere (1.24e6).
  if (estimator == "lh") return coherence == "off" ? 380.0 : 560.0;
  if (estimator == "ii") return 360.0;
  return 560.0;  // cnc, icnc
}

void add_brick_option(CLI::App& command, std::string& brick) {
  command.add_option("--brick", brick,
                     "compute the surface in slabs of N voxel layers (each read with a halo, results equal to the whole "
                     "volume's): auto (only when the whole surface would not fit DLAP_MEMORY_LIMIT), off, or N")
      ->capture_default_str()
      ->group("Memory");
}

Lattice_point Slab_source::lower() const {
  if (whole_) return whole_->lower();
  return {0, 0, 0};
}

std::string Slab_source::reading() const {
  return image_ ? "read from the file, box by box: " + image_->reading : "cut from the volume in memory";
}

std::array<int, 3> Slab_source::dims() const { return whole_ ? whole_->dims() : image_->dims; }

Binary_volume<> Slab_source::read(const Brick& slab) const {
  if (whole_) return brick_volume(*whole_, slab);
  const Lattice_point& l = slab.read_lower;
  return image_->read(Voxel_box{{l[0], l[1], l[2]}, slab.read_dims});
}

namespace {
// The bounding box [lo, hi] of the inside voxels of layers [k0, k1) of `volume` (lo > hi: none).
struct Inside_bounds {
  Lattice_point lo{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  Lattice_point hi{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  void add(const Binary_volume<>& volume, int k0, int k1) {
    const std::array<int, 3> d = volume.dims();
    const std::size_t plane = std::size_t(d[0]) * std::size_t(d[1]);
    for (std::size_t i = std::size_t(k0) * plane; i < std::size_t(k1) * plane; ++i) {
      if (!volume.at(i)) continue;
      const Lattice_point z = volume.point(i);
      for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], z[a]), hi[a] = std::max(hi[a], z[a]);
    }
  }
  double extent(const std::array<double, 3>& spacing) const {
    double e = 0;
    for (std::size_t a = 0; a < 3; ++a)
      if (hi[a] >= lo[a]) e = std::max(e, double(hi[a] - lo[a] + 1) * spacing[a]);
    return e;
  }
};
}  // namespace

Layer_counts::Layer_counts(const Binary_volume<>& volume)
    : surfels(surfels_per_layer(volume)), voxels(voxels_per_layer(volume)) {
  Inside_bounds bounds;
  bounds.add(volume, 0, volume.dims()[2]);
  extent = bounds.extent(volume.spacing());
}

Layer_counts Layer_counts::of_image(const Image_boxes& image, const Progress& progress) {
  // Boxes of `chunk` layers and one more on each side (a layer's surfels need its neighbours),
  // of at most 64 MiB or an eighth of the limit.
  const std::array<int, 3> d = image.dims;
  const double layer = double(d[0]) * double(d[1]);
  const double budget = std::min(64.0 * 1024 * 1024, double(memory_limit_bytes()) / 8);
  const int chunk = int(std::clamp(std::floor(budget / layer) - 2, 1.0, double(d[2])));
  Layer_counts counts;
  Inside_bounds bounds;
  const auto count_progress = progress.percent("counting the surfels of each layer");
  for (int z0 = 0; z0 < d[2]; z0 += chunk) {
    const int z1 = std::min(d[2], z0 + chunk), lo = std::max(0, z0 - 1), hi = std::min(d[2], z1 + 1);
    const Binary_volume<> box = image.read(Voxel_box{{0, 0, lo}, {d[0], d[1], hi - lo}});
    const std::vector<std::size_t> s = surfels_per_layer(box), v = voxels_per_layer(box);
    counts.surfels.insert(counts.surfels.end(), s.begin() + (z0 - lo), s.begin() + (z1 - lo));
    counts.voxels.insert(counts.voxels.end(), v.begin() + (z0 - lo), v.begin() + (z1 - lo));
    bounds.add(box, z0 - lo, z1 - lo);
    count_progress(double(z1) / double(d[2]));
  }
  counts.extent = bounds.extent(image.first.volume.spacing());
  return counts;
}

Layer_counts count_layers(const Slab_source& source, const Progress& progress) {
  if (source.from_file()) return Layer_counts::of_image(*source.image(), progress);
  return Layer_counts(*source.whole());
}

std::string Layer_counts::text() const { return nlohmann::json{{"surfels", surfels}, {"voxels", voxels}, {"extent", extent}}.dump(); }

Layer_counts Layer_counts::from_text(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  Layer_counts counts;
  counts.surfels = j["surfels"].get<std::vector<std::size_t>>();
  counts.voxels = j["voxels"].get<std::vector<std::size_t>>();
  counts.extent = j["extent"].get<double>();
  return counts;
}

std::size_t Layer_counts::total_surfels() const { return std::accumulate(surfels.begin(), surfels.end(), std::size_t(0)); }
std::size_t Layer_counts::total_voxels() const { return std::accumulate(voxels.begin(), voxels.end(), std::size_t(0)); }

void add_brick_refusal(CLI::App& command, const std::string& why) {
  const std::string message = "does not apply to dlap " + command.get_name() + ": " + why;
  command.add_option("--brick")
      ->description("not here: " + why)
      ->check(CLI::Validator([message](std::string&) { return message; }, "", "no slabs"))
      ->group("Memory");
}

Slab_plan plan_slabs(const Slab_source& source, const Layer_counts& counts, const std::string& brick, int halo,
                     double bytes_per_surfel) {
  int asked = 0;
  if (brick != "auto" && brick != "off") {
    std::size_t used = 0;
    try {
      asked = std::stoi(brick, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != brick.size() || asked < 1)
      throw Input_error("--brick: expected auto, off or a positive number of voxel layers, got '" + brick + "'");
  }
  Slab_plan plan;
  plan.halo = halo;
  plan.bytes_per_surfel = bytes_per_surfel;
  const std::array<int, 3> dims = source.dims();
  plan.layers = dims[2];
  // The slab's surfels at the peak, and its voxels (the read box's copy, a byte each).
  const double planes = plane_buffer_bytes();
  auto slab_bytes = [&](std::size_t surfels, int read_layers) {
    return double(surfels) * bytes_per_surfel + double(dims[0]) * double(dims[1]) * double(read_layers) + planes;
  };
  const std::vector<std::size_t>& layers = counts.surfels;
  const std::vector<std::size_t>& voxels = counts.voxels;
  std::vector<std::size_t> prefix(layers.size() + 1, 0);
  std::partial_sum(layers.begin(), layers.end(), prefix.begin() + 1);
  plan.surfels = prefix.back();
  plan.extent = counts.extent;
  plan.reading = source.reading();
  plan.voxels = counts.total_voxels();
  // What is in use, rounded up to 16 MiB: the same plan for the same command, whatever the few
  // MiB a run's start takes (1 process or an MPI rank).
  const double quantum = 16.0 * 1024 * 1024;
  plan.memory_left = double(memory_limit_bytes()) - std::ceil(double(memory_in_use_bytes()) / quantum) * quantum;
  // Read from the file, the whole surface needs the whole volume too.
  const double whole = slab_bytes(plan.surfels, source.from_file() ? dims[2] : 0);
  if (brick == "off" || (brick == "auto" && whole <= plan.memory_left)) {
    plan.reason = brick == "off" ? "--brick off" : "the whole surface fits the memory limit";
    return plan;
  }
  int thickness = asked;
  if (brick == "auto") {
    // The thickest slabs whose largest read box fits.
    for (thickness = dims[2]; thickness >= 1; --thickness) {
      const int read = std::min(dims[2], thickness + 2 * halo);
      if (slab_bytes(largest_read(prefix, voxels, thickness, halo), read) <= plan.memory_left) break;
    }
    if (thickness < 1)
      throw Resource_error("the surface (" + std::to_string(plan.surfels) + " surfels, about " + format_bytes(whole) +
                           ") does not fit the memory left (" + format_bytes(plan.memory_left) + " of DLAP_MEMORY_LIMIT " +
                           format_bytes(double(memory_limit_bytes())) + "), nor does one voxel layer with its halo of " +
                           std::to_string(halo) + " layers (" +
                           format_bytes(slab_bytes(largest_read(prefix, voxels, 1, halo), std::min(dims[2], 1 + 2 * halo))) +
                           "): a larger memory limit, a coarser step or smaller radii and t");
    plan.reason = "the whole surface (" + std::to_string(plan.surfels) + " surfels, about " + format_bytes(whole) +
                  ") does not fit the memory left (" + format_bytes(plan.memory_left) + ")";
    // Slabs whose halos make the work several times the surface's are not chosen silently.
    const std::vector<std::size_t> reads = slab_reads(prefix, voxels, thickness, halo);
    const double work = double(std::accumulate(reads.begin(), reads.end(), std::size_t(0))) /
                        double(std::max<std::size_t>(1, plan.surfels));
    if (work > max_slab_work)
      throw Resource_error(plan.reason + ", and slabs that fit (" + std::to_string(thickness) + " layers, halo " +
                           std::to_string(halo) + ") would compute " + number_text(work) +
                           " times the surface (above " + number_text(max_slab_work) +
                           "): a larger memory limit, smaller radii and t, or --brick N to compute them anyway");
  } else {
    plan.reason = "--brick " + brick;
  }
  plan.thickness = thickness;
  plan.largest_read = largest_read(prefix, voxels, thickness, halo);
  const double largest = slab_bytes(plan.largest_read, std::min(dims[2], thickness + 2 * halo));
  if (largest > plan.memory_left)
    throw Resource_error("--brick " + brick + ": the largest slab with its halo of " + std::to_string(halo) + " layers holds " +
                         std::to_string(plan.largest_read) + " surfels (about " + format_bytes(largest) +
                         "), above the memory left (" + format_bytes(plan.memory_left) + "): fewer layers per slab");
  plan.slabs = make_slabs(source.lower(), dims, thickness, halo);
  return plan;
}

bool whole_surface_surely_fits(const Slab_source& source, double bytes_per_surfel) {
  const double left = double(memory_limit_bytes()) - double(memory_in_use_bytes());
  if (!source.from_file()) return 6.0 * double(source.geometry().count()) * bytes_per_surfel + plane_buffer_bytes() <= left;
  const std::array<int, 3> d = source.dims();
  const double x = d[0], y = d[1], z = d[2];
  const double faces = 3 * x * y * z + x * y + y * z + z * x;
  return faces * bytes_per_surfel + x * y * z + plane_buffer_bytes() <= left;
}

void report_slab_plan(nlohmann::json& summary, const Slab_plan& plan) {
  summary["slabs"] = plan.slabs.size();
  summary["slab_reason"] = plan.reason;
  if (plan.layers > 0) summary["volume_layers"] = plan.layers;
  if (plan.slabs.empty()) return;
  summary["slab_layers"] = plan.thickness;
  summary["slab_halo_layers"] = plan.halo;
  summary["slab_voxels"] = plan.reading;
  summary["largest_slab_surfels"] = plan.largest_read;
}

}  // namespace dlap::cli
