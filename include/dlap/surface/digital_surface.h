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

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dlap/volume/binary_volume.h"
#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"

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

/// Options of make_digital_surface().
struct Digital_surface_options {
  Adjacency adjacency = Adjacency::interior_6;  ///< gluing at non-manifold linels and pointels
  bool parallel = true;  ///< scan the volume on all cores (TBB)
};

/// Names of the face properties the builder adds to the mesh.
namespace property_names {
inline constexpr const char* centroid = "f:centroid";              ///< Point_3, ṡ = h (z + σ e_i / 2)
inline constexpr const char* trivial_normal = "f:trivial_normal";  ///< Vector_3, σ e_i
inline constexpr const char* surfel = "f:surfel";                  ///< Surfel
}  // namespace property_names

/// A face of a Surface_mesh (on a digital surface: a surfel).
using Face_index = Surface_mesh::Face_index;
/// A vertex of a Surface_mesh (on a digital surface: one umbrella of a pointel).
using Vertex_index = Surface_mesh::Vertex_index;

/// Map back from voxel faces (voxel, axis, sign) to mesh faces, by binary search in the
/// sorted surfel keys (8 bytes per surfel).
class Surfel_index {
 public:
  Surfel_index() = default;
  /// The index of the box [lower, lower + dims) with the sorted keys of its surfels.
  Surfel_index(const Lattice_point& lower, const std::array<int, 3>& dims, std::vector<std::uint64_t> keys)
      : lower_(lower), dims_(dims), keys_(std::move(keys)) {}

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
    const std::uint64_t k = key(voxel, axis, sign);
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
    if (it == keys_.end() || *it != k) return std::nullopt;
    return Face_index(static_cast<Surface_mesh::size_type>(it - keys_.begin()));
  }
  /// The mesh face of a surfel.
  std::optional<Face_index> face(const Surfel& s) const { return face(s.voxel, s.axis, s.sign); }
  /// Number of surfels.
  std::size_t size() const { return keys_.size(); }

 private:
  Lattice_point lower_{0, 0, 0};
  std::array<int, 3> dims_{0, 0, 0};
  std::vector<std::uint64_t> keys_;
};

/// The digital surface: the quad mesh, the voxel-face index and the grid step.
/// Property maps are fetched by name (below), so copies of this struct stay consistent.
struct Digital_surface {
  Surface_mesh mesh;                            ///< the quad mesh (face i is surfel i)
  Surfel_index index;                           ///< voxel faces to mesh faces
  double h = 1.0;                               ///< grid step
  std::array<double, 3> origin{0.0, 0.0, 0.0};  ///< world position of lattice point (0, 0, 0)
};

/// The surfel centroids ṡ (property_names::centroid) of a digital surface.
inline Surface_mesh::Property_map<Face_index, Point_3> centroid_map(const Surface_mesh& mesh) {
  return mesh.property_map<Face_index, Point_3>(property_names::centroid).first;
}
/// The trivial normals σ e_i (property_names::trivial_normal) of a digital surface.
inline Surface_mesh::Property_map<Face_index, Vector_3> trivial_normal_map(const Surface_mesh& mesh) {
  return mesh.property_map<Face_index, Vector_3>(property_names::trivial_normal).first;
}
/// The surfel of each face (property_names::surfel) of a digital surface.
inline Surface_mesh::Property_map<Face_index, Surfel> surfel_map(const Surface_mesh& mesh) {
  return mesh.property_map<Face_index, Surfel>(property_names::surfel).first;
}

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

/// Builds ∂_h M of `volume` into `mesh` (cleared first). Face i is the i-th surfel in the
/// order of the voxels (x fastest), then of the directions (-x, +x, -y, +y, -z, +z).
/// Adds the face properties of property_names. Returns the voxel-face index.
/// Throws Input_error when the volume has no inside voxel.
template <class Storage>
Surfel_index make_digital_surface(const Binary_volume<Storage>& volume, Surface_mesh& mesh,
                                  const Digital_surface_options& options = {}) {
  const Lattice_point lo = volume.lower();
  const std::array<int, 3> dims = volume.dims();
  const std::size_t nx = std::size_t(dims[0]), ny = std::size_t(dims[1]), nz = std::size_t(dims[2]);
  const Surfel_index key_maker(lo, dims, {});

  // 1. Surfels, slab by slab (z), in key order.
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
  };
  if (options.parallel)
    tbb::parallel_for(std::size_t(0), nz, scan_slab);
  else
    for (std::size_t k = 0; k < nz; ++k) scan_slab(k);
  std::size_t n = 0;
  for (const auto& keys : slab_keys) n += keys.size();
  if (n == 0) throw Input_error("the voxel set is empty: there is no surface to build");
  check_memory(double(n) * 200.0, "a digital surface of " + std::to_string(n) + " surfels");
  std::vector<std::uint64_t> keys;
  keys.reserve(n);
  for (auto& slab : slab_keys) {
    keys.insert(keys.end(), slab.begin(), slab.end());
    std::vector<std::uint64_t>().swap(slab);
  }
  // Surfels from their keys (same order).
  std::vector<Surfel> surfels(n);
  for (std::size_t f = 0; f < n; ++f) {
    const std::uint64_t linear = keys[f] / 6;
    const int d = int(keys[f] % 6);
    surfels[f].voxel = volume.point(std::size_t(linear));
    surfels[f].axis = d / 2;
    surfels[f].sign = (d % 2) ? 1 : -1;
  }
  Surfel_index index(lo, dims, std::move(keys));

  // 2. Glue halfedges across linels: halfedge 4f + m is edge m of face f.
  std::vector<std::uint32_t> opposite(4 * n);
  auto glue = [&](std::size_t f) {
    const Surfel& s = surfels[f];
    for (int m = 0; m < 4; ++m) {
      const internal::Linel_direction d = internal::halfedge_direction(s.axis, s.sign, m);
      const Surfel t = internal::next_surfel_across_linel(volume, s, d.axis, d.sign, options.adjacency);
      // From t, the same linel lies towards L - centre(t), in doubled coordinates.
      std::array<int, 3> linel{2 * s.voxel[0], 2 * s.voxel[1], 2 * s.voxel[2]};
      linel[s.axis] += s.sign;
      linel[d.axis] += d.sign;
      std::array<int, 3> towards{linel[0] - 2 * t.voxel[0], linel[1] - 2 * t.voxel[1], linel[2] - 2 * t.voxel[2]};
      towards[t.axis] -= t.sign;
      int b = 0;
      while (b < 3 && towards[b] == 0) ++b;
      const int mt = internal::halfedge_toward(t.axis, t.sign, b, towards[b] > 0 ? 1 : -1);
      const std::optional<Face_index> g = index.face(t);
      opposite[4 * f + std::size_t(m)] = std::uint32_t(4 * std::size_t(*g) + std::size_t(mt));
    }
  };
  if (options.parallel)
    tbb::parallel_for(std::size_t(0), n, glue);
  else
    for (std::size_t f = 0; f < n; ++f) glue(f);

  // 3. Vertices: one per umbrella, i.e. per orbit of h -> opposite(next(h)) (halfedges into
  // the same pointel). A pointel with several umbrellas becomes several vertices.
  auto next_halfedge = [](std::uint32_t h) { return (h & ~std::uint32_t(3)) | ((h + 1) & 3); };
  const std::uint32_t unassigned = ~std::uint32_t(0);
  std::vector<std::uint32_t> target(4 * n, unassigned);
  std::vector<Point_3> points;
  points.reserve(n + 16);
  const double h = volume.h();
  const std::array<double, 3> origin = volume.origin();
  for (std::uint32_t start = 0; start < 4 * n; ++start) {
    if (target[start] != unassigned) continue;
    const std::uint32_t v = std::uint32_t(points.size());
    // Target of halfedge 4f + m is corner m + 1 of face f.
    const Surfel& s = surfels[start / 4];
    const auto corner = internal::surfel_corners(s.sign)[(start + 1) % 4];
    std::array<double, 3> p;
    for (int a = 0; a < 3; ++a) p[a] = s.voxel[a];
    p[s.axis] += 0.5 * s.sign;
    p[(s.axis + 1) % 3] += 0.5 * corner[0];
    p[(s.axis + 2) % 3] += 0.5 * corner[1];
    points.emplace_back(origin[0] + h * p[0], origin[1] + h * p[1], origin[2] + h * p[2]);
    std::uint32_t e = start;
    do {
      target[e] = v;
      e = opposite[next_halfedge(e)];
    } while (e != start);
  }

  // 4. The Surface_mesh, wired directly (no search for existing edges: the gluing is known).
  mesh.clear();
  mesh.reserve(Surface_mesh::size_type(points.size()), Surface_mesh::size_type(2 * n), Surface_mesh::size_type(n));
  for (const Point_3& p : points) mesh.add_vertex(p);
  for (std::size_t f = 0; f < n; ++f) mesh.add_face();
  using Halfedge_index = Surface_mesh::Halfedge_index;
  std::vector<Halfedge_index> halfedge(4 * n);
  for (std::uint32_t e = 0; e < 4 * n; ++e) {
    if (e < opposite[e]) {
      halfedge[e] = mesh.add_edge();
      halfedge[opposite[e]] = mesh.opposite(halfedge[e]);
    }
  }
  for (std::uint32_t e = 0; e < 4 * n; ++e) {
    const Face_index f{Surface_mesh::size_type(e / 4)};
    const Vertex_index v{Surface_mesh::size_type(target[e])};
    mesh.set_target(halfedge[e], v);
    mesh.set_face(halfedge[e], f);
    mesh.set_next(halfedge[e], halfedge[next_halfedge(e)]);
    mesh.set_halfedge(v, halfedge[e]);
    if (e % 4 == 0) mesh.set_halfedge(f, halfedge[e]);
  }

  // 5. Face properties.
  auto centroids = mesh.add_property_map<Face_index, Point_3>(property_names::centroid).first;
  auto normals = mesh.add_property_map<Face_index, Vector_3>(property_names::trivial_normal).first;
  auto cells = mesh.add_property_map<Face_index, Surfel>(property_names::surfel).first;
  for (std::size_t i = 0; i < n; ++i) {
    const Surfel& s = surfels[i];
    const Face_index f{Surface_mesh::size_type(i)};
    std::array<double, 3> c{double(s.voxel[0]), double(s.voxel[1]), double(s.voxel[2])};
    c[s.axis] += 0.5 * s.sign;
    centroids[f] = Point_3(origin[0] + h * c[0], origin[1] + h * c[1], origin[2] + h * c[2]);
    std::array<double, 3> t{0.0, 0.0, 0.0};
    t[s.axis] = s.sign;
    normals[f] = Vector_3(t[0], t[1], t[2]);
    cells[f] = s;
  }
  return index;
}

/// Convenience: the digital surface of a volume, with its index and step.
template <class Storage>
Digital_surface make_digital_surface(const Binary_volume<Storage>& volume, const Digital_surface_options& options = {}) {
  Digital_surface surface;
  surface.index = make_digital_surface(volume, surface.mesh, options);
  surface.h = volume.h();
  surface.origin = volume.origin();
  return surface;
}

/// V - E + F of a mesh.
template <class PolygonMesh>
long euler_characteristic(const PolygonMesh& mesh) {
  return long(num_vertices(mesh)) - long(num_edges(mesh)) + long(num_faces(mesh));
}

}  // namespace dlap

#endif
