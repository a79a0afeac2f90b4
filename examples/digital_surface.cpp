// Tutorial 1: from shapes and images to digital surfaces.
//
// A shape is digitized at step h (Gauss digitization: the voxels whose centre is inside),
// or read from a voxel image; its boundary, the digital surface, owns the voxels and a CGAL
// Surface_mesh of quads, with typed maps per surfel: centroid, trivial normal, the voxel it bounds.
//
//   usage: digital_surface [DATA_DIR]
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/surface/dual_triangulation.h>
#include <dlap/shapes/implicit_shapes.h>
#include <dlap/io/volume_io.h>

#include <iostream>
#include <string>

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : "data";

  //! [digitize]
  // 1. Digitize a torus (major radius 1, minor radius 0.4) at h = 0.05.
  const dlap::Torus_shape torus(Eigen::Vector3d::Zero(), 1.0, 0.4);
  const dlap::Binary_volume<> voxels = dlap::gauss_digitize(torus, 0.05);
  //! [digitize]

  //! [surface]
  // 2. Its digital surface: face i is surfel i, with property maps for its data.
  const dlap::Digital_surface surface(voxels);
  const auto centroid = surface.centroid_map();
  const auto normal = surface.trivial_normal_map();
  const dlap::Face_index first = dlap::Digital_surface::face(0);
  std::cout << "torus: " << surface.number_of_surfels() << " surfels, Euler characteristic "
            << dlap::euler_characteristic(surface.mesh()) << "\n"
            << "  first surfel: centroid " << centroid[first] << ", trivial normal " << normal[first] << "\n";
  //! [surface]

  // 3. From a voxel face back to its mesh face.
  const dlap::Surfel s = surface.surfel_map()[first];
  std::cout << "  it bounds voxel (" << s.voxel[0] << ", " << s.voxel[1] << ", " << s.voxel[2]
            << ") on its " << (s.sign > 0 ? "+" : "-") << "xyz"[s.axis] << " side: face "
            << *surface.index().face(s.voxel, s.axis, s.sign) << "\n";

  // 4. The dual triangulation Γ (vertices at centroids) and Γ^P (projected on the torus).
  const dlap::Surface_mesh gamma = dlap::make_dual_triangulation(surface);
  const dlap::Surface_mesh gamma_p = dlap::make_projected_dual_triangulation(surface, [&](const dlap::Point_3& p) {
    const Eigen::Vector3d q = torus.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
    return dlap::Point_3(q.x(), q.y(), q.z());
  });
  std::cout << "  Γ and Γ^P: " << gamma.number_of_vertices() << " vertices, " << gamma_p.number_of_faces() << " triangles\n";

  // 5. A real image: the bunny, voxels of value >= 1.
  const dlap::Digital_surface bunny(dlap::read_voxel_image(data + "/bunny-64.vol"));
  std::cout << "bunny-64.vol: " << bunny.volume().count() << " voxels, " << bunny.number_of_surfels()
            << " surfels, Euler characteristic " << dlap::euler_characteristic(bunny.mesh()) << "\n";
  return dlap::euler_characteristic(surface.mesh()) == 0 ? 0 : 1;
}
