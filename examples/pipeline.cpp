// Tutorial 0: the whole pipeline on a voxel image, one stage per step.
//
//   voxel image -> Digital_surface -> II normals and measures μ -> L_h
//               -> mean curvature, eigenfunctions, heat diffusion, geodesic distances
//
// The image is the segmented bunny of data/bunny-32.vol, in voxel units (h = 1): lengths are
// in voxels, areas in voxels², curvatures per voxel, eigenvalues per voxel². The results
// become face properties of one PLY file that MeshLab or ParaView colour-maps.
//
//   usage: pipeline DATA_DIR [OUT.ply]   (default OUT: bunny-32-pipeline.ply)
#include <dlap/applications/geodesics.h>
#include <dlap/applications/heat_diffusion.h>
#include <dlap/applications/mean_curvature.h>
#include <dlap/applications/spectrum.h>
#include <dlap/estimation/corrected_curvature.h>
#include <dlap/estimation/normal_estimation.h>
#include <dlap/io/mesh_output.h>
#include <dlap/io/volume_io.h>
#include <dlap/operators/heat_laplacian.h>
#include <dlap/surface/digital_surface.h>
#include <dlap/surface/dual_triangulation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: pipeline DATA_DIR [OUT.ply]\n";
    return 2;
  }
  const std::string out = argc > 2 ? argv[2] : "bunny-32-pipeline.ply";
  try {
    //! [pipeline_surface]
    // 1. Voxels -> digital surface. The surface owns the voxels, the quads (face i = surfel i)
    // and the grid; every later stage reads what it needs from it.
    dlap::Digital_surface surface(dlap::read_voxel_image(std::string(argv[1]) + "/bunny-32.vol"));
    dlap::Surface_mesh& mesh = surface.mesh();  // the results become its face properties

    // 2. II normals with R = 3 voxels, given (the default, 2 L^(2/3) h^(1/3), follows the shape's
    // length L = 3V/A) and the measures μ, kept in the surface.
    const dlap::Normals_info normals =
        dlap::estimate_normals(surface, dlap::Normal_estimator::ii, dlap::parameters::radius(3.0));
    //! [pipeline_surface]
    std::printf("bunny-32: %zu surfels, area %.1f voxels² (II radius %.1f, %zu fallbacks)\n",
                surface.number_of_surfels(), normals.area, normals.radius, normals.fallbacks);

    //! [pipeline_operator]
    // 3. L_h with t = 2 voxels² (σ = √(2t) = 2 voxels: the kernel spans several voxels).
    const dlap::Heat_laplacian L(surface, dlap::parameters::t(2.0));

    // 4. Mean curvature two ways: -1/2 n̂ · L_h x, and the corrected normal current (R = 3).
    auto h_lh = mesh.add_property_map<dlap::Face_index, double>("f:lh_mean_curvature").first;
    dlap::estimate_heat_laplacian_mean_curvature(surface, L, h_lh);
    auto h_cnc = mesh.add_property_map<dlap::Face_index, double>("f:cnc_mean_curvature").first;
    dlap::estimate_corrected_mean_curvatures(surface, h_cnc, dlap::Corrected_normal_field::constant,
                                             dlap::parameters::radius(3.0));
    //! [pipeline_operator]

    //! [pipeline_applications]
    // 5. The first eigenpairs of L_h (A φ = λ M φ, A = M L_h).
    dlap::Spectrum_options spectrum;
    spectrum.count = 4;
    const dlap::Eigenpairs eigen = dlap::heat_laplacian_eigenpairs(L, spectrum);
    auto phi1 = mesh.add_property_map<dlap::Face_index, double>("f:phi1").first;
    for (dlap::Face_index f : mesh.faces()) phi1[f] = eigen.vectors(Eigen::Index(std::size_t(f)), 1);

    // 6. Heat diffusion of a unit of heat put on the surfel of largest μ: 10 implicit steps of τ = 1.
    const dlap::Heat_diffusion diffusion(L, 1.0);
    Eigen::Index source = 0;
    diffusion.mass().maxCoeff(&source);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(diffusion.size());
    u[source] = 1.0 / diffusion.mass()[source];
    const Eigen::VectorXd heat = diffusion.steps(u, 10);
    auto heat_map = mesh.add_property_map<dlap::Face_index, double>("f:heat").first;
    for (dlap::Face_index f : mesh.faces()) heat_map[f] = heat[Eigen::Index(std::size_t(f))];

    // 7. Geodesic distances from the same surfel by CGAL's heat method on Γ (vertex i = surfel i).
    const dlap::Surface_mesh gamma = dlap::make_dual_triangulation(surface);
    std::vector<double> distance(gamma.number_of_vertices());
    dlap::heat_method_distances(gamma, dlap::Vertex_index(std::uint32_t(source)), CGAL::make_property_map(distance));
    auto distance_map = mesh.add_property_map<dlap::Face_index, double>("f:distance").first;
    for (dlap::Face_index f : mesh.faces()) distance_map[f] = distance[std::size_t(f)];
    //! [pipeline_applications]

    dlap::write_mesh(out, mesh, false, "dlap example pipeline: bunny-32");

    // Checks, each against a property that holds whatever the data: λ0 = 0 (constants are in
    // the kernel of L_h); the heat 1ᵀ M u is conserved by implicit Euler; a closed blob has a
    // positive mean curvature on average (∫ H dA > 0), for both estimators; the distance is 0
    // at its source and positive elsewhere.
    double integral_lh = 0, integral_cnc = 0;
    const auto mu = surface.measure_map();
    for (dlap::Face_index f : mesh.faces()) integral_lh += h_lh[f] * mu[f], integral_cnc += h_cnc[f] * mu[f];
    const double farthest = *std::max_element(distance.begin(), distance.end());
    double nearest_other = farthest;
    for (std::size_t i = 0; i < distance.size(); ++i)
      if (Eigen::Index(i) != source) nearest_other = std::min(nearest_other, distance[i]);
    std::printf("∫H dA: %.2f (L_h), %.2f (CNC) voxels; λ = %.2e, %.4f, %.4f, %.4f per voxel²\n", integral_lh, integral_cnc,
                eigen.values[0], eigen.values[1], eigen.values[2], eigen.values[3]);
    std::printf("heat after 10 steps: %.15f (1 at the start); geodesic distance to the farthest surfel %.1f voxels\n",
                diffusion.heat(heat), farthest);
    std::cout << "wrote " << out << "\n";
    const bool ok = std::abs(eigen.values[0]) < 1e-8 && std::abs(diffusion.heat(heat) - 1.0) < 1e-10 && integral_lh > 0 &&
                    integral_cnc > 0 && std::abs(distance[std::size_t(source)]) < 1e-9 * farthest && nearest_other > 0;
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "pipeline: " << e.what() << "\n";
    return 2;
  }
}
