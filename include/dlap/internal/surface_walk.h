// Implementation detail of the estimators and operators that gather a surfel's neighbourhood
// along the surface (corrected_curvature.h's balls, local_scales.cpp's curvature radii,
// sheet_heat_laplacian.cpp's restricted kernel): the faces across each edge of the quads, a
// breadth-first walk across them, and an order of the faces that keeps near faces near in memory.
//
// What a walk reaches is the connected part, across edges, of the faces it enters that holds the
// seed: thin parts of a shape across the neighbourhood stay out. Its order is fixed by the
// neighbours' order (halfedges_around_face), so sums in walk order do not depend on how the faces
// are numbered: renumbering them (spatial_order) changes the memory traffic, not a result's bits.
#ifndef DLAP_INTERNAL_SURFACE_WALK_H
#define DLAP_INTERNAL_SURFACE_WALK_H

#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dlap/support/errors.h"
#include "dlap/support/kernel.h"

namespace dlap::internal {

/// The faces across the four edges of every quad, in halfedges_around_face order; a border edge
/// names the face itself (a walk has seen it already). Throws Input_error for a face that is not
/// a quad.
using Quad_neighbours = std::vector<std::array<std::uint32_t, 4>>;

inline Quad_neighbours quad_neighbours(const Surface_mesh& mesh) {
  Quad_neighbours next(mesh.number_of_faces());
  for (Surface_mesh::Face_index f : mesh.faces()) {
    std::size_t k = 0;
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      if (k == 4) throw Input_error("surface walk: face " + std::to_string(std::size_t(f)) + " is not a quad");
      const Surface_mesh::Face_index g = mesh.face(mesh.opposite(h));
      next[std::size_t(f)][k++] = std::uint32_t(g == Surface_mesh::null_face() ? f : g);
    }
    if (k != 4) throw Input_error("surface walk: face " + std::to_string(std::size_t(f)) + " is not a quad");
  }
  return next;
}

inline Eigen::Vector3d to_eigen(const Point_3& p) { return Eigen::Vector3d(p.x(), p.y(), p.z()); }
inline Eigen::Vector3d to_eigen(const Vector_3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

/// The cube of side `step` that holds each of the points centre(0), ..., centre(n − 1), as its
/// three coordinates counted from the lowest point (at most 2^21 − 1 each).
template <class Centre>
std::vector<std::array<std::uint32_t, 3>> cubes_of(std::size_t n, Centre&& centre, double step) {
  std::vector<std::array<std::uint32_t, 3>> cubes(n);
  if (n == 0) return cubes;
  Eigen::Vector3d low = centre(0);
  for (std::size_t i = 0; i < n; ++i) low = low.cwiseMin(centre(i));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d c = centre(i);
    for (int a = 0; a < 3; ++a)
      cubes[i][std::size_t(a)] = std::uint32_t(std::clamp(std::floor((c[a] - low[a]) / step), 0.0, double(0x1fffff)));
  }
  return cubes;
}

/// The faces sorted along a Morton (Z-order) curve of their centres quantised by `step`: order[k]
/// is the face put at position k. Faces near on the surface get near positions, so a walk over a
/// neighbourhood reads few cache lines and consecutive neighbourhoods share them.
inline std::vector<std::uint32_t> spatial_order(const std::vector<Eigen::Vector3d>& centres, double step) {
  const std::size_t n = centres.size();
  auto spread = [](std::uint64_t v) {  // 21 bits to every third of 63
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
  };
  const auto cubes = cubes_of(n, [&](std::size_t i) { return centres[i]; }, step);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) key |= spread(cubes[i][std::size_t(a)]) << a;
    keyed[i] = {key, std::uint32_t(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = keyed[k].second;
  return order;
}

/// `next` with the faces renumbered by `order` (spatial_order): face k of the result is face
/// order[k], its neighbours renumbered and kept in their order.
inline Quad_neighbours renumbered(const Quad_neighbours& next, const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> position(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) position[order[k]] = std::uint32_t(k);
  Quad_neighbours result(next.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t e = 0; e < 4; ++e) result[k][e] = position[next[order[k]][e]];
  return result;
}

/// The faces grouped into patches: the parts, connected across edges, of the faces whose
/// centres fall in one cube of a grid of side `block`. A walk that finds a patch wholly inside
/// what it gathers takes it at once (its sums precomputed) and goes on from the faces around it.
struct Surface_patches {
  std::vector<std::uint32_t> patch_of;        ///< face -> its patch
  std::vector<std::uint32_t> first_face;      ///< patch p's faces: faces[first_face[p] .. first_face[p + 1])
  std::vector<std::uint32_t> faces;
  /// p's neighbouring patches, each with its faces across p's border: contact q = first_contact[p]
  /// .. first_contact[p + 1] names the patch neighbour[q] and its faces contacts[first_face_of_contact[q] ..
  /// first_face_of_contact[q + 1]).
  std::vector<std::uint32_t> first_contact, neighbour, first_face_of_contact, contacts;

  std::size_t size() const { return first_face.size() - 1; }
};

/// The patches of the faces whose centres are centre(0), ..., centre(n − 1), in cubes of side `block`.
template <class Centre>
Surface_patches surface_patches(const Quad_neighbours& next, Centre&& centre, double block) {
  const std::size_t n = next.size();
  Surface_patches patches;
  if (n == 0) {
    patches.first_face.assign(1, 0), patches.first_contact.assign(1, 0), patches.first_face_of_contact.assign(1, 0);
    return patches;
  }
  const auto cube = cubes_of(n, centre, block);
  constexpr std::uint32_t none = ~std::uint32_t(0);
  patches.patch_of.assign(n, none);
  patches.first_face.push_back(0);
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (patches.patch_of[seed] != none) continue;
    const std::uint32_t id = std::uint32_t(patches.first_face.size() - 1);
    const std::size_t begin = patches.faces.size();
    patches.patch_of[seed] = id;
    patches.faces.push_back(std::uint32_t(seed));
    for (std::size_t q = begin; q < patches.faces.size(); ++q)
      for (const std::uint32_t g : next[patches.faces[q]])
        if (patches.patch_of[g] == none && cube[g] == cube[seed]) patches.patch_of[g] = id, patches.faces.push_back(g);
    patches.first_face.push_back(std::uint32_t(patches.faces.size()));
  }
  patches.first_contact.push_back(0);
  patches.first_face_of_contact.push_back(0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> across;  // (patch, face) across p's border
  for (std::size_t p = 0; p + 1 < patches.first_face.size(); ++p) {
    across.clear();
    for (std::uint32_t k = patches.first_face[p]; k < patches.first_face[p + 1]; ++k)
      for (const std::uint32_t g : next[patches.faces[k]])
        if (patches.patch_of[g] != p) across.emplace_back(patches.patch_of[g], g);
    std::sort(across.begin(), across.end());
    across.erase(std::unique(across.begin(), across.end()), across.end());
    for (std::size_t j = 0; j < across.size(); ++j) {
      if (j == 0 || across[j].first != across[j - 1].first) {
        if (j > 0) patches.first_face_of_contact.push_back(std::uint32_t(patches.contacts.size()));
        patches.neighbour.push_back(across[j].first);
      }
      patches.contacts.push_back(across[j].second);
    }
    if (!across.empty()) patches.first_face_of_contact.push_back(std::uint32_t(patches.contacts.size()));
    patches.first_contact.push_back(std::uint32_t(patches.neighbour.size()));
  }
  return patches;
}

/// A breadth-first walk across edges, one per thread: it keeps a visit stamp per face, so that
/// successive walks clear nothing.
class Surface_walk {
 public:
  /// Calls enter(f) once for every face reached from `seed` (itself first), in breadth-first
  /// order; the walk crosses the edges of the faces for which enter returns true, and of no
  /// other. Returns how many faces it entered.
  template <class Enter>
  std::size_t walk(const Quad_neighbours& next, std::uint32_t seed, Enter&& enter) {
    start(next.size(), taken_.size());
    std::uint32_t* queue = queue_.data();
    std::uint32_t* stamp = stamp_.data();
    const std::uint32_t mark = mark_;
    std::size_t tail = 1, entered = 0;
    queue[0] = seed;
    stamp[seed] = mark;
    for (std::size_t q = 0; q < tail; ++q) {
      const std::uint32_t f = queue[q];
      if (!enter(f)) continue;
      ++entered;
      // Without a branch: whether a neighbour is new is as likely as not.
      for (const std::uint32_t g : next[f]) {
        queue[tail] = g;
        tail += stamp[g] != mark;
        stamp[g] = mark;
      }
    }
    return entered;
  }

  /// The walk above, taking whole patches: at the first face reached of a patch p for which
  /// whole(p) is true, take(p) is called instead of enter() for each of its faces; the walk goes
  /// on to the neighbouring patches, taking at once those whole too, and from the faces across
  /// the border of the others. whole(p) must mean that enter() would return true for every face
  /// of p: the faces reached are then the same. Returns the faces entered or taken.
  template <class Whole, class Take, class Enter>
  std::size_t walk(const Quad_neighbours& next, const Surface_patches& patches, std::uint32_t seed, Whole&& whole, Take&& take,
                   Enter&& enter) {
    start(next.size(), patches.size());
    std::uint32_t* queue = queue_.data();
    std::uint32_t* stamp = stamp_.data();
    std::uint32_t* taken = taken_.data();
    std::uint32_t* partial = partial_.data();  // patches known not whole in this walk
    const std::uint32_t mark = mark_;
    std::size_t tail = 1, entered = 0;
    queue[0] = seed;
    stamp[seed] = mark;
    auto reach = [&](std::uint32_t g) {
      queue[tail] = g;
      tail += (stamp[g] != mark) & (taken[patches.patch_of[g]] != mark);
      stamp[g] = mark;
    };
    auto is_whole = [&](std::uint32_t p) {
      if (partial[p] == mark) return false;
      if (whole(p)) return true;
      partial[p] = mark;
      return false;
    };
    auto take_from = [&](std::uint32_t first) {
      stack_.assign(1, first);
      taken[first] = mark;
      while (!stack_.empty()) {
        const std::uint32_t p = stack_.back();
        stack_.pop_back();
        take(p);
        entered += patches.first_face[p + 1] - patches.first_face[p];
        for (std::uint32_t c = patches.first_contact[p]; c < patches.first_contact[p + 1]; ++c) {
          const std::uint32_t q = patches.neighbour[c];
          if (taken[q] == mark) continue;
          if (is_whole(q)) {
            taken[q] = mark;
            stack_.push_back(q);
            continue;
          }
          for (std::uint32_t k = patches.first_face_of_contact[c]; k < patches.first_face_of_contact[c + 1]; ++k)
            reach(patches.contacts[k]);
        }
      }
    };
    for (std::size_t q = 0; q < tail; ++q) {
      const std::uint32_t f = queue[q], p = patches.patch_of[f];
      if (taken[p] == mark) continue;
      if (is_whole(p)) {
        take_from(p);
        continue;
      }
      if (!enter(f)) continue;
      ++entered;
      for (const std::uint32_t g : next[f]) reach(g);
    }
    return entered;
  }

 private:
  // A new mark; the stamps are cleared only when the sizes change or the marks wrap around. The
  // queue holds every face once, and one more slot for each of a face's four neighbours.
  void start(std::size_t faces, std::size_t patches) {
    if (stamp_.size() != faces || taken_.size() != patches)
      stamp_.assign(faces, 0), taken_.assign(patches, 0), partial_.assign(patches, 0), queue_.resize(faces + 4), mark_ = 0;
    if (++mark_ == 0) {
      for (auto* stamps : {&stamp_, &taken_, &partial_}) std::fill(stamps->begin(), stamps->end(), 0);
      mark_ = 1;
    }
  }

  std::vector<std::uint32_t> stamp_, queue_, taken_, partial_, stack_;
  std::uint32_t mark_ = 0;
};

}  // namespace dlap::internal

#endif
