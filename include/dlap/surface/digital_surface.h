/// \file
/// The digital surface ∂_h M of a voxel set as a CGAL Surface_mesh of quads (METHOD §2).
///
/// Faces are surfels (face i is surfel i), vertices are pointels, every face is
/// counter-clockwise seen from outside (so CGAL's face normal is the trivial normal).
///
/// Topology rule. Two inside voxels that share only an edge or a corner would make that
/// linel or pointel non-manifold. The builder glues surfels across each linel with the
/// bel adjacency of the chosen digital topology:
///  - Adjacency::interior_6 (default): the inside is 6-connected, the outside 18-connected;
///    diagonal inside voxels are separate, the surface wraps around each of them, and the
///    shared linels and pointels are split (duplicated vertices at the same position);
///  - Adjacency::interior_18: the inside is 18-connected, the outside 6-connected; diagonal
///    inside voxels across a linel are joined by a tunnel-free saddle.
///
/// Pointels are then split into as many vertices as they have umbrellas (cycles of surfels
/// around them), so the result is always a closed, oriented 2-manifold, with one connected
/// component per (inside component, outside component) pair that touch.
#ifndef DLAP_DIGITAL_SURFACE_H
#define DLAP_DIGITAL_SURFACE_H

#include "dlap/support/parallel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <array>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dlap/volume/binary_volume.h"
#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"
#include "dlap/support/scale_rules.h"

#include <CGAL/boost/graph/graph_traits_Surface_mesh.h>

namespace dlap {

/// A surfel: the square between the inside voxel `voxel` and its outside neighbour
/// `voxel + sign e_axis`. Its trivial normal is `sign e_axis`.
struct Surfel {
  Lattice_point voxel{0, 0, 0};  ///< the inside voxel
  int axis = 0;  ///< 0, 1, 2 for x, y, z
  int sign = 1;  ///< +1 or -1

  friend bool operator==(const Surfel& a, const Surfel& b) {
    return a.voxel == b.voxel && a.axis == b.axis && a.sign == b.sign;
  }
};

/// Digital topology used to glue surfels at non-manifold places (see the file comment).
enum class Adjacency { interior_6, interior_18 };

/// Options of Digital_surface and make_digital_surface_mesh().
struct Digital_surface_options {
  Adjacency adjacency = Adjacency::interior_6;  ///< gluing at non-manifold linels and pointels
  bool parallel = true;  ///< scan the volume on all cores (TBB)
};

namespace internal {
// Face properties of the mesh a Digital_surface owns (what is estimated; the surfels, centroids
// and trivial normals are decoded from the index). Only Digital_surface reads them by name;
// every other module gets typed maps from it. The plain numeric ones ("f:mu") are written to
// PLY by write_mesh under their name without "f:".
inline constexpr const char* normal_property = "f:normal";                  // Vector_3, estimated n̂
inline constexpr const char* measure_property = "f:mu";                     // double, μ(s)
}  // namespace internal

/// A face of a Surface_mesh (on a digital surface: a surfel).
using Face_index = Surface_mesh::Face_index;
/// A vertex of a Surface_mesh (on a digital surface: one umbrella of a pointel).
using Vertex_index = Surface_mesh::Vertex_index;

/// Map back from voxel faces (voxel, axis, sign) to mesh faces, by binary search in the
/// sorted surfel keys (8 bytes per surfel) of the voxel's row, found in a table of where each
/// row (y, z) of the box starts (4 bytes a row).
class Surfel_index {
 public:
  Surfel_index() = default;
  /// The index of the box [lower, lower + dims) with the sorted keys of its surfels.
  Surfel_index(const Lattice_point& lower, const std::array<int, 3>& dims, std::vector<std::uint64_t> keys)
      : lower_(lower), dims_(dims), keys_(std::move(keys)) {
    if (keys_.empty()) return;
    // row_start_[r]: the first key of row r = linear / nx or of a later one (the keys are sorted).
    const std::uint64_t nx = std::uint64_t(dims_[0]), rows = std::uint64_t(dims_[1]) * std::uint64_t(dims_[2]);
    row_start_.assign(rows + 1, std::uint32_t(keys_.size()));
    std::uint64_t next = 0;  // the first row whose start is not set yet
    for (std::size_t i = 0; i < keys_.size(); ++i)
      for (const std::uint64_t row = keys_[i] / 6 / nx; next <= row; ++next) row_start_[next] = std::uint32_t(i);
  }

  /// Key of a voxel face: 6 * (linear index of the voxel in the box) + 2 * axis + (sign > 0).
  std::uint64_t key(const Lattice_point& voxel, int axis, int sign) const {
    const std::uint64_t linear =
        std::uint64_t(voxel[0] - lower_[0]) +
        std::uint64_t(dims_[0]) * (std::uint64_t(voxel[1] - lower_[1]) + std::uint64_t(dims_[1]) * std::uint64_t(voxel[2] - lower_[2]));
    return 6 * linear + std::uint64_t(2 * axis + (sign > 0 ? 1 : 0));
  }
  /// The mesh face of the surfel (voxel, axis, sign), if that voxel face is a surfel.
  std::optional<Face_index> face(const Lattice_point& voxel, int axis, int sign) const {
    for (int a = 0; a < 3; ++a)
      if (voxel[a] < lower_[a] || voxel[a] >= lower_[a] + dims_[a]) return std::nullopt;
    if (keys_.empty()) return std::nullopt;
    const std::uint64_t k = key(voxel, axis, sign);
    const std::size_t row = std::size_t(voxel[1] - lower_[1]) + std::size_t(dims_[1]) * std::size_t(voxel[2] - lower_[2]);
    const auto first = keys_.begin() + std::ptrdiff_t(row_start_[row]), last = keys_.begin() + std::ptrdiff_t(row_start_[row + 1]);
    const auto it = std::lower_bound(first, last, k);
    if (it == last || *it != k) return std::nullopt;
    return Face_index(static_cast<Surface_mesh::size_type>(it - keys_.begin()));
  }
  /// The mesh face of a surfel.
  std::optional<Face_index> face(const Surfel& s) const { return face(s.voxel, s.axis, s.sign); }
  /// Number of surfels.
  std::size_t size() const { return keys_.size(); }
  /// Surfel i (face i), decoded from its key.
  Surfel surfel(std::size_t i) const { return decoder()(i); }

  /// Decodes surfel i from the sorted keys; holds the keys' address, which a move of the index
  /// keeps (like a Surface_mesh property map), so a map built on it follows its Digital_surface.
  struct Decoder {
    const std::uint64_t* keys = nullptr;  ///< the sorted keys
    Lattice_point lower{0, 0, 0};         ///< the box's lowest voxel
    std::uint64_t nx = 1;                 ///< the box's width (x)
    std::uint64_t ny = 1;                 ///< the box's depth (y)
    /// Surfel i.
    Surfel operator()(std::size_t i) const {
      const std::uint64_t key = keys[i], linear = key / 6, row = linear / nx;
      const int d = int(key - 6 * linear);
      Surfel s;
      s.voxel = {lower[0] + int(linear - row * nx), lower[1] + int(row % ny), lower[2] + int(row / ny)};
      s.axis = d / 2;
      s.sign = (d % 2) ? 1 : -1;
      return s;
    }
  };
  /// The decoder of this index (valid while the index, or the index it was moved to, lives).
  Decoder decoder() const {
    return {keys_.data(), lower_, std::uint64_t(std::max(dims_[0], 1)), std::uint64_t(std::max(dims_[1], 1))};
  }

 private:
  Lattice_point lower_{0, 0, 0};
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> row_start_;  // rows (y, z) + 1 entries
};

namespace internal {
// What the decoded maps compute from a surfel.
struct Surfel_itself {
  Surfel operator()(const Surfel& s) const { return s; }
};
struct Surfel_centroid {
  std::array<double, 3> origin{0.0, 0.0, 0.0}, spacing{1.0, 1.0, 1.0};
  Point_3 operator()(const Surfel& s) const {
    std::array<double, 3> c{double(s.voxel[0]), double(s.voxel[1]), double(s.voxel[2])};
    c[s.axis] += 0.5 * s.sign;
    return Point_3(origin[0] + spacing[0] * c[0], origin[1] + spacing[1] * c[1], origin[2] + spacing[2] * c[2]);
  }
};
struct Surfel_trivial_normal {
  Vector_3 operator()(const Surfel& s) const {
    std::array<double, 3> t{0.0, 0.0, 0.0};
    t[s.axis] = s.sign;
    return Vector_3(t[0], t[1], t[2]);
  }
};
}  // namespace internal

/// A readable property map Face_index -> `Value`, computed from the face's surfel decoded from
/// the voxel-face index: no storage per face (the keys are the index's 8 bytes a surfel), so a
/// surface of 10^7 surfels does not hold copies of what its keys already say. Read it with
/// `map[f]` or `get(map, f)`. Digital_surface gives three: the surfels, their centroids ṡ and
/// their trivial normals σ e_i.
template <class Value, class Compute>
class Decoded_surfel_map {
 public:
  using key_type = Face_index;                        ///< a face
  using value_type = Value;                           ///< what the map gives
  using reference = Value;                            ///< by value: nothing is stored
  using category = boost::readable_property_map_tag;  ///< read-only
  /// A map of no surface (assign one to use it).
  Decoded_surfel_map() = default;
  /// The map of the surfels `decode` reads, through `compute`.
  Decoded_surfel_map(const Surfel_index::Decoder& decode, const Compute& compute) : decode_(decode), compute_(compute) {}
  /// The value of face `f`.
  Value operator[](Face_index f) const { return compute_(decode_(std::size_t(f))); }
  /// The value of face `f`.
  friend Value get(const Decoded_surfel_map& m, Face_index f) { return m[f]; }

 private:
  Surfel_index::Decoder decode_;
  Compute compute_;
};

namespace internal {

// Corners of a surfel in (j, k) = ((axis + 1) % 3, (axis + 2) % 3) half-steps, counter-clockwise
// seen from the outside: e_j x e_k = e_axis, so the order reverses with the sign.
inline std::array<std::array<int, 2>, 4> surfel_corners(int sign) {
  if (sign > 0) return {{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
  return {{{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}};
}

// Halfedge m of a surfel goes from corner m to corner m + 1; the linel it lies on is in
// direction (axis b, sign tau) from the surfel's centre.
struct Linel_direction {
  int axis;
  int sign;
};
inline Linel_direction halfedge_direction(int axis, int sign, int m) {
  const auto c = surfel_corners(sign);
  const int dj = c[m][0] + c[(m + 1) % 4][0], dk = c[m][1] + c[(m + 1) % 4][1];
  if (dj != 0) return {(axis + 1) % 3, dj > 0 ? 1 : -1};
  return {(axis + 2) % 3, dk > 0 ? 1 : -1};
}
inline int halfedge_toward(int axis, int sign, int b, int tau) {
  for (int m = 0; m < 4; ++m) {
    const Linel_direction d = halfedge_direction(axis, sign, m);
    if (d.axis == b && d.sign == tau) return m;
  }
  return -1;
}

// Bel adjacency (METHOD §2): the surfel that follows `s` across its linel in direction
// (b, tau). v = s.voxel (inside), w = v + sign e_axis (outside), v' = v + tau e_b, w' = w + tau e_b.
template <class Volume>
Surfel next_surfel_across_linel(const Volume& volume, const Surfel& s, int b, int tau, Adjacency adjacency) {
  Lattice_point v1 = s.voxel;
  v1[b] += tau;
  Lattice_point w1 = v1;
  w1[s.axis] += s.sign;
  const bool v1_in = volume.contains(v1), w1_in = volume.contains(w1);
  const bool concave = w1_in && (v1_in || adjacency == Adjacency::interior_18);
  if (concave) return Surfel{w1, b, -tau};         // turn into the inside: surfel between w' and w
  if (v1_in) return Surfel{v1, s.axis, s.sign};   // same plane
  return Surfel{s.voxel, b, tau};                 // turn around v
}

}  // namespace internal

namespace internal {

// Step 1 of the builder: the keys of every surfel, slab by slab (z), in key order. The memory
// of the surface is checked as the keys are found, each time their count doubles (from 2^20),
// so that the keys stored before a refusal are a small part of the limit; then for the total.
// Throws Input_error when there is no surfel.
template <class Storage>
std::vector<std::uint64_t> surfel_keys(const Binary_volume<Storage>& volume, const Surfel_index& key_maker, bool parallel) {
  const Lattice_point lo = volume.lower();
  const std::array<int, 3> dims = volume.dims();
  const std::size_t nx = std::size_t(dims[0]), ny = std::size_t(dims[1]), nz = std::size_t(dims[2]);
  // `partial`: n surfels found so far, the surface has at least these.
  auto check = [](std::size_t n, bool partial) {
    const std::string what = std::string("a digital surface of ") + (partial ? "at least " : "") + std::to_string(n) + " surfels";
    // Surface_mesh numbers its halfedges (4 a surfel) with 32-bit integers.
    if (n >= (std::size_t(1) << 30))
      throw Resource_error(what + ": more than 2^30, the most a Surface_mesh of quads can number (32-bit indices); "
                           "process the volume in parts");
    check_memory(double(n) * internal::surface_bytes_per_surfel, what);
  };
  std::atomic<std::size_t> found{0}, next_check{std::size_t(1) << 20};
  std::mutex checking;
  std::vector<std::vector<std::uint64_t>> slab_keys(nz);
  auto scan_slab = [&](std::size_t k) {
    std::vector<std::uint64_t>& keys = slab_keys[k];
    Lattice_point z{0, 0, lo[2] + int(k)};
    for (std::size_t j = 0; j < ny; ++j) {
      z[1] = lo[1] + int(j);
      for (std::size_t i = 0; i < nx; ++i) {
        z[0] = lo[0] + int(i);
        if (!volume.at(i + nx * (j + ny * k))) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (int sign = -1; sign <= 1; sign += 2) {
            Lattice_point w = z;
            w[axis] += sign;
            if (!volume.contains(w)) keys.push_back(key_maker.key(z, axis, sign));
          }
      }
    }
    const std::size_t so_far = found.fetch_add(keys.size()) + keys.size();
    if (so_far >= next_check.load()) {
      const std::lock_guard<std::mutex> lock(checking);
      if (so_far >= next_check.load()) {
        check(so_far, true);
        next_check.store(2 * so_far);
      }
    }
  };
  if (parallel)
    internal::parallel_for_each_index(nz, scan_slab);
  else
    for (std::size_t k = 0; k < nz; ++k) scan_slab(k);
  const std::size_t n = found.load();
  if (n == 0) throw Input_error("the voxel set is empty: there is no surface to build");
  check(n, false);
  std::vector<std::uint64_t> keys;
  keys.reserve(n);
  for (auto& slab : slab_keys) {
    keys.insert(keys.end(), slab.begin(), slab.end());
    std::vector<std::uint64_t>().swap(slab);
  }
  return keys;
}

// Step 2: halfedge 4f + m is edge m of face f; opposite[e] is the halfedge across its linel,
// following the bel adjacency.
template <class Storage>
std::vector<std::uint32_t> glue_surfels(const Binary_volume<Storage>& volume, const Surfel_index& index,
                                        const Digital_surface_options& options) {
  const std::size_t n = index.size();
  const Surfel_index::Decoder surfel = index.decoder();
  std::vector<std::uint32_t> opposite(4 * n);
  auto glue = [&](std::size_t f) {
    const Surfel s = surfel(f);
    for (int m = 0; m < 4; ++m) {
      const Linel_direction d = halfedge_direction(s.axis, s.sign, m);
      const Surfel t = next_surfel_across_linel(volume, s, d.axis, d.sign, options.adjacency);
      // From t, the same linel lies towards L - centre(t), in doubled coordinates.
      std::array<int, 3> linel{2 * s.voxel[0], 2 * s.voxel[1], 2 * s.voxel[2]};
      linel[s.axis] += s.sign;
      linel[d.axis] += d.sign;
      std::array<int, 3> towards{linel[0] - 2 * t.voxel[0], linel[1] - 2 * t.voxel[1], linel[2] - 2 * t.voxel[2]};
      towards[t.axis] -= t.sign;
      int b = 0;
      while (b < 3 && towards[b] == 0) ++b;
      const int mt = halfedge_toward(t.axis, t.sign, b, towards[b] > 0 ? 1 : -1);
      const std::optional<Face_index> g = index.face(t);
      opposite[4 * f + std::size_t(m)] = std::uint32_t(4 * std::size_t(*g) + std::size_t(mt));
    }
  };
  if (options.parallel)
    internal::parallel_for_each_index(n, glue);
  else
    for (std::size_t f = 0; f < n; ++f) glue(f);
  return opposite;
}

inline std::uint32_t next_halfedge(std::uint32_t h) { return (h & ~std::uint32_t(3)) | ((h + 1) & 3); }

// Runs run(c, e0, e1) on the chunks [e0, e1) of 2^16 halfedges, on all cores or in order; every
// chunk's work depends on the chunk alone, so the mesh is the same on any number of cores.
template <class Run>
void for_each_halfedge_chunk(std::size_t halfedges, bool parallel, Run&& run) {
  constexpr std::size_t chunk = std::size_t(1) << 16;
  const std::size_t chunks = (halfedges + chunk - 1) / chunk;
  auto one = [&](std::size_t c) { run(c, c * chunk, std::min(halfedges, (c + 1) * chunk)); };
  if (parallel)
    internal::parallel_for_each_index(chunks, one);
  else
    for (std::size_t c = 0; c < chunks; ++c) one(c);
}

// Step 3: the Surface_mesh (cleared, possibly already sized), wired directly (no search for
// existing edges: the gluing is known).
// Vertices are the umbrellas, i.e. the orbits of h -> opposite(next(h)) (the halfedges into one
// pointel): a pointel with several umbrellas becomes several vertices. Numbered as a scan of
// the halfedges in order would meet them (by the first halfedge of each orbit), edges by their
// first halfedge, and each vertex keeps the last halfedge into it: the mesh a serial
// add_vertex / add_edge loop builds, here on all cores and without a copy of the points.
inline void wire_quad_mesh(const Surfel_index& index, const std::vector<std::uint32_t>& opposite,
                           const std::array<double, 3>& spacing, const std::array<double, 3>& origin, bool parallel,
                           Surface_mesh& mesh) {
  const std::size_t n = index.size(), halfedges = 4 * n;
  const Surfel_index::Decoder surfel = index.decoder();
  auto orbit_next = [&](std::uint32_t e) { return opposite[next_halfedge(e)]; };
  auto first_of_orbit = [&](std::uint32_t e) {
    for (std::uint32_t f = orbit_next(e); f != e; f = orbit_next(f))
      if (f < e) return false;
    return true;
  };
  // Vertices and edges that start in each chunk, then where each chunk's numbering starts.
  const std::size_t chunks = (halfedges + (std::size_t(1) << 16) - 1) >> 16;
  std::vector<std::uint32_t> first_vertex(chunks + 1, 0), first_edge(chunks + 1, 0);
  for_each_halfedge_chunk(halfedges, parallel, [&](std::size_t c, std::size_t e0, std::size_t e1) {
    for (std::size_t e = e0; e < e1; ++e) {
      first_vertex[c + 1] += first_of_orbit(std::uint32_t(e)) ? 1 : 0;
      first_edge[c + 1] += e < opposite[e] ? 1 : 0;
    }
  });
  for (std::size_t c = 0; c < chunks; ++c) first_vertex[c + 1] += first_vertex[c], first_edge[c + 1] += first_edge[c];
  mesh.resize(Surface_mesh::size_type(first_vertex[chunks]), Surface_mesh::size_type(first_edge[chunks]),
              Surface_mesh::size_type(n));
  using Halfedge_index = Surface_mesh::Halfedge_index;
  std::vector<std::uint32_t> halfedge(halfedges);  // mesh halfedge of halfedge e
  for_each_halfedge_chunk(halfedges, parallel, [&](std::size_t c, std::size_t e0, std::size_t e1) {
    std::uint32_t edge = first_edge[c];
    for (std::size_t e = e0; e < e1; ++e)
      if (e < opposite[e]) halfedge[e] = 2 * edge, halfedge[opposite[e]] = 2 * edge + 1, ++edge;
  });
  for_each_halfedge_chunk(halfedges, parallel, [&](std::size_t c, std::size_t e0, std::size_t e1) {
    std::uint32_t v = first_vertex[c];
    for (std::size_t e = e0; e < e1; ++e) {
      const std::uint32_t start = std::uint32_t(e);
      if (!first_of_orbit(start)) continue;
      // The target of halfedge 4f + m is corner m + 1 of face f.
      const Surfel s = surfel(start / 4);
      const auto corner = surfel_corners(s.sign)[(start + 1) % 4];
      std::array<double, 3> p{double(s.voxel[0]), double(s.voxel[1]), double(s.voxel[2])};
      p[s.axis] += 0.5 * s.sign;
      p[(s.axis + 1) % 3] += 0.5 * corner[0];
      p[(s.axis + 2) % 3] += 0.5 * corner[1];
      const Vertex_index vertex{Surface_mesh::size_type(v++)};
      mesh.point(vertex) = Point_3(origin[0] + spacing[0] * p[0], origin[1] + spacing[1] * p[1], origin[2] + spacing[2] * p[2]);
      std::uint32_t last = start, h = start;
      do {
        mesh.set_target(Halfedge_index(halfedge[h]), vertex);
        last = std::max(last, h);
        h = orbit_next(h);
      } while (h != start);
      mesh.set_halfedge(vertex, Halfedge_index(halfedge[last]));
    }
  });
  // Each task writes its own halfedges' face and next, and the prev of their nexts.
  for_each_halfedge_chunk(halfedges, parallel, [&](std::size_t, std::size_t e0, std::size_t e1) {
    for (std::size_t e = e0; e < e1; ++e) {
      const Halfedge_index h(halfedge[e]);
      const Face_index f{Surface_mesh::size_type(e / 4)};
      mesh.set_face(h, f);
      mesh.set_next(h, Halfedge_index(halfedge[next_halfedge(std::uint32_t(e))]));
      if (e % 4 == 0) mesh.set_halfedge(f, h);
    }
  });
}

}  // namespace internal

/// Throws Input_error when a voxel of `volume` (or the one beside it) lies more than 2^32 voxel
/// sizes from the world origin along an axis: positions are doubles, which resolve a point there
/// only to 2^-20 voxel, and every distance the estimators and operators take between surfels
/// would carry that error (10^15 voxels away, an eighth of a voxel). Such a grid is refused
/// rather than computed wrong.
template <class Storage>
void check_grid_resolves_voxels(const Binary_volume<Storage>& volume) {
  constexpr double farthest = 4294967296.0;  // 2^32 voxels
  static const char* const axes[] = {"x", "y", "z"};
  const Lattice_point lo = volume.lower(), hi = volume.upper();
  for (int a = 0; a < 3; ++a) {
    const double s = volume.spacing()[a], o = volume.origin()[a];
    const double far = std::max(std::abs(o + s * (double(lo[a]) - 1)), std::abs(o + s * (double(hi[a]) + 1))) / s;
    if (!(far <= farthest))
      throw Input_error("the grid lies " + number_text(far) + " voxels from the world origin along " + axes[a] +
                        " (origin " + number_text(o) + ", voxel size " + number_text(s) +
                        "): positions that far are resolved only to " + number_text(far * 0x1p-52) +
                        " voxel; place the origin within 2^32 voxels of the object (--origin, or origin= in Python)");
  }
}

/// Builds the quad mesh of ∂_h M of `volume` into `mesh` (cleared first), for any voxel
/// storage; Digital_surface (below) owns one built this way. Face i is the i-th surfel in the
/// order of the voxels (x fastest), then of the directions (-x, +x, -y, +y, -z, +z). Returns
/// the voxel-face index, which also decodes the surfel of each face (Surfel_index::surfel()).
/// Throws Input_error when the volume has no inside voxel.
template <class Storage>
Surfel_index make_digital_surface_mesh(const Binary_volume<Storage>& volume, Surface_mesh& mesh,
                                       const Digital_surface_options& options = {}) {
  const Surfel_index key_maker(volume.lower(), volume.dims(), {});
  Surfel_index index(volume.lower(), volume.dims(), internal::surfel_keys(volume, key_maker, options.parallel));
  // The mesh's halfedges, edges and faces (a closed quad mesh has 2n edges) are allocated and
  // cleared on one thread (Surface_mesh fills them serially) while the others glue the surfels.
  const auto n = Surface_mesh::size_type(index.size());
  mesh.clear();
  auto allocate = [&] { mesh.resize(0, 2 * n, n); };
  std::vector<std::uint32_t> opposite;
  if (options.parallel) {
    std::future<void> allocation = std::async(std::launch::async, allocate);
    opposite = internal::glue_surfels(volume, index, options);
    allocation.get();
  } else {
    allocate();
    opposite = internal::glue_surfels(volume, index, options);
  }
  internal::wire_quad_mesh(index, opposite, volume.spacing(), volume.origin(), options.parallel, mesh);
  return index;
}

/// Where the lattice lies in space: lattice point z is the voxel centred at
/// `origin + spacing ∘ z` (component-wise). One spacing per axis, so that anisotropic voxels
/// can be described; the estimators and operators need isotropic voxels for now (step()).
struct Grid_geometry {
  std::array<double, 3> origin{0.0, 0.0, 0.0};   ///< world position of lattice point (0, 0, 0)
  std::array<double, 3> spacing{1.0, 1.0, 1.0};  ///< voxel size along x, y, z

  /// True when the three spacings are equal.
  bool is_isotropic() const { return spacing[0] == spacing[1] && spacing[1] == spacing[2]; }
  /// The grid step h of isotropic voxels. Throws Input_error for anisotropic ones.
  double step() const {
    if (!is_isotropic())
      throw Input_error("anisotropic voxels (spacing " + number_text(spacing[0]) + ", " + number_text(spacing[1]) + ", " +
                        number_text(spacing[2]) + ") are not supported by this computation yet");
    return spacing[0];
  }
  /// Area of a surfel orthogonal to `axis`: the product of the two other voxel sizes.
  double surfel_area(int axis) const { return spacing[(axis + 1) % 3] * spacing[(axis + 2) % 3]; }
  /// World position of the half-lattice point q = 2 z + e (e ∈ {0, 1}^3 picks face centres).
  Point_3 half_lattice_point(const std::array<int, 3>& q) const {
    return Point_3(origin[0] + 0.5 * spacing[0] * q[0], origin[1] + 0.5 * spacing[1] * q[1],
                   origin[2] + 0.5 * spacing[2] * q[2]);
  }
};

/// What produced the normals a Digital_surface holds (see estimate_normals()).
struct Normals_info {
  std::string estimator;        ///< "ii", "trivial", "true", "jet", "vcm" or a caller's name
  double radius = 0.0;          ///< the estimator's radius (a length; 0 when it has none)
  std::size_t fallbacks = 0;    ///< surfels given their trivial normal because the estimate was degenerate
  double area = 0.0;            ///< Σ μ(s), the estimated area
  std::size_t massless = 0;     ///< surfels with μ(s) = 0 (normal orthogonal to the surfel's own)
  std::size_t repaired = 0;     ///< II: surfels whose normal came from a ball smaller than `radius`
  std::size_t oriented_by_trivial = 0;  ///< II: surfels whose normal no ball oriented clearly, turned towards n_s
  double smallest_radius = 0.0;  ///< II: the smallest ball the repair may use (a length)
  std::size_t local_scale_passes = 0;  ///< local scales: passes of ρ(s) and the normals (0: one L for the surface)
  double least_local_length = 0.0;     ///< local scales: the smallest ℓ(s) (a length)
  double median_local_length = 0.0;    ///< local scales: the median ℓ(s) (a length)
  double largest_local_length = 0.0;   ///< local scales: the largest ℓ(s) (a length)
  std::size_t reduced_local_length = 0;  ///< local scales: surfels with ℓ(s) < L
  std::size_t smallest_local_length = 0;  ///< local scales: surfels at the smallest ℓ allowed (2 grid steps)
};

class Digital_surface;

/// μ(s) = a(s) |n̂(s) · n_s| (a(s): the area of the surfel, h^2 for cubes, the product of
/// the two voxel sizes across it otherwise) of any normals (a readable Face_index -> Vector_3 map) into
/// `measures`; returns the estimated area Σ μ (METHOD §3). Digital_surface::set_normals() uses
/// it for the surface's own normals.
template <class NormalMap, class MeasureMap>
double compute_surfel_measures(const Digital_surface& surface, const NormalMap& normals, MeasureMap measures);

/// The digital surface ∂_h M of a voxel set, and what is estimated on it.
///
/// It owns the voxels (a Binary_volume), the quad mesh (face i is surfel i), the voxel-face
/// index and the grid geometry, so that no algorithm needs a grid step or a volume passed
/// beside it. The typed maps (centroids ṡ, trivial normals, surfels) are fixed at construction.
/// Estimated normals n̂ and measures μ(s) = h^2 |n̂ · n_s| are set once by estimate_normals()
/// (normal_estimation.h) or set_normals(), and read by the operators and estimators that need
/// them (L_h, CNC, Ĥ); normals_info() says which estimator and radius gave them.
///
/// What a surfel is (its voxel, axis and sign, its centroid and trivial normal) is decoded from
/// the voxel-face index, so it takes no face property; what is estimated on it lives as a face
/// property of mesh(), found by the class itself, so copies stay consistent. Callers may add
/// their own face properties to mesh() (for instance to write them with write_mesh); they
/// must not remove faces or vertices.
class Digital_surface {
 public:
  /// Face index -> ṡ (world coordinates), read-only, decoded.
  using Centroid_map = Decoded_surfel_map<Point_3, internal::Surfel_centroid>;
  /// Face index -> σ e_i, read-only, decoded.
  using Trivial_normal_map = Decoded_surfel_map<Vector_3, internal::Surfel_trivial_normal>;
  /// Face index -> an estimated normal n̂ (a face property).
  using Normal_map = Surface_mesh::Property_map<Face_index, Vector_3>;
  /// Face index -> the surfel, read-only, decoded.
  using Surfel_map = Decoded_surfel_map<Surfel, internal::Surfel_itself>;
  /// Face index -> μ(s).
  using Measure_map = Surface_mesh::Property_map<Face_index, double>;

  /// An empty surface (no surfel); assign a built one to use it.
  Digital_surface() = default;
  /// Builds ∂_h M of `volume` (make_digital_surface_mesh). Throws Input_error when the
  /// volume has no inside voxel, Resource_error when the surface would not fit in memory.
  explicit Digital_surface(Binary_volume<> volume, const Digital_surface_options& options = {})
      : volume_(std::move(volume)) {
    check_grid_resolves_voxels(volume_);
    index_ = make_digital_surface_mesh(volume_, mesh_, options);
    grid_.origin = volume_.origin();
    grid_.spacing = volume_.spacing();
    length_scale_ = volume_.is_isotropic() ? volume_to_area_length(volume_.count(), number_of_surfels(), volume_.h())
                                           : anisotropic_length_scale();
  }

  /// The voxel set.
  const Binary_volume<>& volume() const { return volume_; }
  /// The quad mesh (face i is surfel i).
  const Surface_mesh& mesh() const { return mesh_; }
  /// The quad mesh, to add face or vertex properties of one's own.
  Surface_mesh& mesh() { return mesh_; }
  /// Voxel faces -> mesh faces.
  const Surfel_index& index() const { return index_; }
  /// Origin and spacing of the lattice.
  const Grid_geometry& grid() const { return grid_; }
  /// The grid step h (isotropic voxels; Input_error otherwise).
  double h() const { return grid_.step(); }
  /// The step of the rules of radii and times (R = k L^(2/3) h^(1/3)): h for cubes, the largest
  /// voxel size for anisotropic voxels (the coarsest sampling bounds what an estimator sees).
  double sampling_step() const {
    const std::array<double, 3>& s = grid_.spacing;
    return grid_.is_isotropic() ? h() : std::max({s[0], s[1], s[2]});
  }
  /// The shape's length L = 3V/A (volume_to_area_length(): the radius for a ball), in the
  /// units of h: the L of the default radii and times (scale_rules.h).
  double length_scale() const { return length_scale_; }
  /// The area of the voxel faces, Σ a(s) (n h^2 for cubes): the staircase's area, not the
  /// surface's (Σ μ estimates that: Normals_info::area).
  double digital_area() const {
    if (grid_.is_isotropic()) return double(number_of_surfels()) * h() * h();
    const auto surfels = surfel_map();
    double area = 0;
    for (Face_index f : mesh_.faces()) area += grid_.surfel_area(surfels[f].axis);
    return area;
  }
  /// Number of surfels n (= faces of mesh()).
  std::size_t number_of_surfels() const { return std::size_t(mesh_.number_of_faces()); }
  /// The face of surfel i.
  static Face_index face(std::size_t i) { return Face_index(Surface_mesh::size_type(i)); }

  /// ṡ of every face.
  Centroid_map centroid_map() const { return Centroid_map(decoder(), {grid_.origin, grid_.spacing}); }
  /// σ e_i of every face.
  Trivial_normal_map trivial_normal_map() const { return Trivial_normal_map(decoder(), {}); }
  /// The surfel of every face.
  Surfel_map surfel_map() const { return Surfel_map(decoder(), {}); }
  /// 2 (ṡ - origin) / h per axis: the integer half-lattice coordinates of every centroid.
  std::vector<std::array<int, 3>> half_lattice() const {
    const Surfel_map cells = surfel_map();
    std::vector<std::array<int, 3>> q(number_of_surfels());
    for (std::size_t i = 0; i < q.size(); ++i) {
      const Surfel& s = cells[face(i)];
      q[i] = {2 * s.voxel[0], 2 * s.voxel[1], 2 * s.voxel[2]};
      q[i][s.axis] += s.sign;
    }
    return q;
  }

  /// True once normals were set (estimate_normals() or set_normals()).
  bool has_normals() const { return has_normals_; }
  /// The estimated normals n̂. Throws Input_error when none were set.
  Normal_map normal_map() const {
    require_normals();
    return find<Vector_3>(internal::normal_property);
  }
  /// μ(s) = h^2 |n̂(s) · n_s|. Throws Input_error when no normals were set.
  Measure_map measure_map() const {
    require_normals();
    return find<double>(internal::measure_property);
  }
  /// μ(s) as a vector (surfel order).
  std::vector<double> measures() const {
    const Measure_map mu = measure_map();
    std::vector<double> values(number_of_surfels());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = mu[face(i)];
    return values;
  }
  /// Which estimator gave the normals, its radius, its fallbacks and the area Σ μ.
  const Normals_info& normals_info() const {
    require_normals();
    return normals_info_;
  }

  /// How each surfel's normal was obtained (surfel order; the codes of Normal_repair of
  /// normal_estimation.h: 0 none, 1 a smaller ball, 2 turned towards n_s, 3 n_s) and the radius
  /// of the ball it came from (a length, 0 for n_s): set with the II normals by
  /// estimate_normals(), empty for other normals.
  const std::vector<std::uint8_t>& normal_repairs() const { return normal_repairs_; }
  /// See normal_repairs().
  const std::vector<double>& normal_radii() const { return normal_radii_; }
  /// Records the repairs of the current normals (normal_repairs()); set_normals() clears them.
  void set_normal_repairs(std::vector<std::uint8_t> repairs, std::vector<double> radii) {
    if (repairs.size() != number_of_surfels() || radii.size() != number_of_surfels())
      throw Input_error("set_normal_repairs: one repair code and one radius per surfel are needed");
    normal_repairs_ = std::move(repairs);
    normal_radii_ = std::move(radii);
  }

  /// The radii of curvature ρ̂(s) measured on the normals before their local scales (surfel order,
  /// lengths; infinity where flat): set by estimate_normals_at_local_scales(), null otherwise.
  /// Every radius rule that runs on this surface then uses the local length ℓ(s) of each surfel
  /// (with_length_scale_of, scale_rules.h's local_length_scale), but those of the normals and of
  /// the corrected curvatures, which take the feature radii.
  const std::shared_ptr<const std::vector<double>>& curvature_radii() const { return curvature_radii_; }
  /// The feature radii ρ(s) = feature_radius(ρ̂(s), |∇Ĥ(s)|, ΔĤ(s), L) (scale_rules.h) that the
  /// current normals were estimated with, and that cnc and icnc take (with_feature_scales_of):
  /// set by estimate_normals_at_local_scales(), null otherwise.
  const std::shared_ptr<const std::vector<double>>& feature_radii() const { return feature_radii_; }
  /// Records the feature radii of the current normals (feature_radii()); set_normals() clears them.
  void set_feature_radii(std::shared_ptr<const std::vector<double>> radii) {
    if (radii && radii->size() != number_of_surfels()) throw Input_error("set_feature_radii: one radius per surfel is needed");
    feature_radii_ = std::move(radii);
  }
  /// Records the radii of curvature of the current normals (curvature_radii()); set_normals()
  /// clears them.
  void set_curvature_radii(std::shared_ptr<const std::vector<double>> radii) {
    if (radii && radii->size() != number_of_surfels())
      throw Input_error("set_curvature_radii: one radius per surfel is needed");
    curvature_radii_ = std::move(radii);
  }

  /// Sets the normals n̂ from any readable Face_index -> Vector_3 map (unit, outward) and
  /// computes the measures μ(s) = h^2 |n̂(s) · n_s| (METHOD §3). `info.area` and
  /// `info.massless` are filled in.
  template <class NormalMap>
  void set_normals(const NormalMap& normals, Normals_info info) {
    normal_repairs_.clear();
    normal_radii_.clear();
    curvature_radii_.reset();
    feature_radii_.reset();
    Normal_map stored = mesh_.add_property_map<Face_index, Vector_3>(internal::normal_property).first;
    Measure_map mu = mesh_.add_property_map<Face_index, double>(internal::measure_property).first;
    for (Face_index f : mesh_.faces()) stored[f] = get(normals, f);
    info.area = compute_surfel_measures(*this, stored, mu);
    info.massless = 0;
    for (Face_index f : mesh_.faces()) info.massless += mu[f] == 0.0 ? 1 : 0;
    normals_info_ = std::move(info);
    has_normals_ = true;
  }

 private:
  // 3V/A with A = (2/3) of the digital area, as volume_to_area_length() for cubes.
  double anisotropic_length_scale() const {
    const double area = digital_area();
    const std::array<double, 3>& s = grid_.spacing;
    if (area <= 0) throw Input_error("the length scale of an empty surface is undefined");
    return 4.5 * double(volume_.count()) * s[0] * s[1] * s[2] / area;
  }

  Surfel_index::Decoder decoder() const {
    if (index_.size() == 0) throw Input_error("the digital surface is empty: it has no surfels");
    return index_.decoder();
  }
  template <class T>
  Surface_mesh::Property_map<Face_index, T> find(const char* name) const {
    const auto found = mesh_.property_map<Face_index, T>(name);
    if (!found.second) throw Input_error(std::string("the digital surface is empty or has no ") + name + " property");
    return found.first;
  }
  void require_normals() const {
    if (!has_normals())
      throw Input_error("the digital surface has no estimated normals yet: call estimate_normals() first");
  }

  Binary_volume<> volume_;
  Surface_mesh mesh_;
  Surfel_index index_;
  Grid_geometry grid_;
  double length_scale_ = 0.0;
  Normals_info normals_info_;
  std::vector<std::uint8_t> normal_repairs_;
  std::vector<double> normal_radii_;
  std::shared_ptr<const std::vector<double>> curvature_radii_;
  std::shared_ptr<const std::vector<double>> feature_radii_;
  bool has_normals_ = false;  // not the existence of "f:mu": a caller may add such a property to mesh()
};

/// `np` with length_scale set to surface.length_scale() when it is not set, and with the
/// surface's curvature radii (local scales) when it has some and `np` none: the default L and
/// ℓ(s) of every algorithm that runs on a digital surface.
template <class NP>
NP with_length_scale_of(const Digital_surface& surface, const NP& np) {
  const NP scaled = np.length_scale_value() ? np : np.length_scale(surface.length_scale());
  return np.curvature_radii_value() || !surface.curvature_radii() ? scaled : scaled.curvature_radii(surface.curvature_radii());
}

/// with_length_scale_of(), with the surface's feature radii where it has them: the ℓ(s) of the
/// normals and of the corrected curvatures (cnc, icnc), whose balls follow the surface and gain
/// from a ball within the feature; ii and jet, whose balls take every voxel or point within
/// them, measure worse on balls that small and keep the radii of curvature.
template <class NP>
NP with_feature_scales_of(const Digital_surface& surface, const NP& np) {
  if (np.curvature_radii_value() || !surface.feature_radii()) return with_length_scale_of(surface, np);
  return with_length_scale_of(surface, np.curvature_radii(surface.feature_radii()));
}

template <class NormalMap, class MeasureMap>
double compute_surfel_measures(const Digital_surface& surface, const NormalMap& normals, MeasureMap measures) {
  const Grid_geometry& grid = surface.grid();
  const std::array<double, 3> surfel_area{grid.surfel_area(0), grid.surfel_area(1), grid.surfel_area(2)};
  const auto trivial = surface.trivial_normal_map();
  const auto surfels = surface.surfel_map();
  double area = 0.0;
  for (Face_index f : surface.mesh().faces()) {
    const double mu = surfel_area[surfels[f].axis] * std::abs(get(normals, f) * trivial[f]);
    put(measures, f, mu);
    area += mu;
  }
  return area;
}

/// V - E + F of a mesh.
template <class PolygonMesh>
long euler_characteristic(const PolygonMesh& mesh) {
  return long(num_vertices(mesh)) - long(num_edges(mesh)) + long(num_faces(mesh));
}

}  // namespace dlap

#endif
