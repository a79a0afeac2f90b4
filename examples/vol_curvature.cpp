// Tutorial 4: mean curvature of a voxel image (METHOD §7).
//
// Read the segmented bunny (`data/bunny-64.vol`), extract its digital surface, estimate II
// normals and two mean-curvature estimators (the corrected normal current and L_h), and write
// them as face properties of a PLY file that MeshLab or ParaView colour-maps.
//
//   usage: vol_curvature DATA_DIR [OUT.ply]   (default OUT: bunny-64-curvature.ply)
#include <dlap/estimation/corrected_curvature.h>
#include <dlap/surface/digital_surface.h>
#include <dlap/applications/mean_curvature.h>
#include <dlap/io/mesh_output.h>
#include <dlap/estimation/normal_estimation.h>
#include <dlap/io/volume_io.h>

#include <algorithm>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: vol_curvature DATA_DIR [OUT.ply]\n";
    return 2;
  }
  const std::string out = argc > 2 ? argv[2] : "bunny-64-curvature.ply";
  try {
    //! [load_volume]
    // 1. The voxels (value >= 1 is inside) in voxel units: h = 1, so H is per voxel.
    dlap::Digital_surface surface(dlap::read_voxel_image(std::string(argv[1]) + "/bunny-64.vol"));
    dlap::Surface_mesh& mesh = surface.mesh();  // to add the estimates as face properties
    //! [load_volume]

    // 2. II normals and Ĥ_II from the same balls, at the default R = 1.5 L^(2/3) h^(1/3): L is the
    // bunny's length 3V/A (surface.length_scale(), in voxels here), so R follows its size in
    // voxels. The surface keeps the normals with the measures μ(s) for the estimators below.
    auto normals = mesh.add_property_map<dlap::Face_index, dlap::Vector_3>("f:ii_normal").first;
    auto h_ii = mesh.add_property_map<dlap::Face_index, double>("f:ii_mean_curvature").first;
    const dlap::II_summary ii = dlap::estimate_ii_normals(surface, normals, h_ii);
    surface.set_normals(normals, {"ii", ii.radius, ii.fallbacks});

    //! [curvature]
    // 3. The corrected normal current (the most accurate estimator in doc/curvature.md), at the
    // default R = L^(2/3) h^(1/3).
    auto h_cnc = mesh.add_property_map<dlap::Face_index, double>("f:cnc_mean_curvature").first;
    const dlap::Corrected_curvature_summary cnc = dlap::estimate_corrected_mean_curvatures(surface, h_cnc);

    // 4. Ĥ_{L_h} = -1/2 n̂ · L_h x at the default t = 0.3 L^(5/3) h^(1/3) (voxels²).
    auto h_lh = mesh.add_property_map<dlap::Face_index, double>("f:lh_mean_curvature").first;
    const double t = dlap::estimate_heat_laplacian_mean_curvature(surface, h_lh);
    //! [curvature]

    // 5. Summary and the PLY.
    auto range = [&](auto map) {
      double lo = map[*mesh.faces().begin()], hi = lo;
      for (auto f : mesh.faces()) lo = std::min(lo, map[f]), hi = std::max(hi, map[f]);
      return std::make_pair(lo, hi);
    };
    const auto [lo, hi] = range(h_cnc);
    std::cout << "bunny-64: " << mesh.number_of_faces() << " surfels, L = " << surface.length_scale() << " voxels\n"
              << "II radius " << ii.radius << "; H (CNC, R = " << cnc.radius << "): [" << lo << ", " << hi << "] per voxel\n"
              << "H (L_h, t = " << t << "): [" << range(h_lh).first << ", " << range(h_lh).second << "]\n";
    //! [write_ply]
    // Binary PLY; every numeric "f:" property (μ and the three H estimates) becomes a face property.
    dlap::write_mesh(out, mesh, false, "dlap example vol_curvature: bunny-64");
    std::cout << "wrote " << out << "\n";
    //! [write_ply]
    // The bunny is a closed blob: its mean curvature is mostly positive.
    std::size_t positive = 0;
    for (auto f : mesh.faces()) positive += h_cnc[f] > 0;
    return positive > mesh.number_of_faces() / 2 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "vol_curvature: " << e.what() << "\n";
    return 2;
  }
}
