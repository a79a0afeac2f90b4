// Tutorial 6: eigenfunctions of L_h on a voxelized mesh (METHOD §5, §8).
//
// Voxelize a closed mesh (the trefoil knot tube of data/tref.off), build L_h on the digital
// surface and solve A φ = λ M φ (A = M L_h, M = diag(μ)) for the λ of smallest |λ|; the φ become
// face properties of a PLY file (colour-map phi1, phi2, ... in MeshLab or ParaView). L_h's kernel
// is Euclidean: it couples the knot's strands where they nearly touch (0.25 apart at the
// crossings), which lifts the smoothest modes well above the tube's own.
//
//   usage: mesh_eigenfunctions [DATA_DIR [OUT.ply]]   (defaults: data, tref-eigenfunctions.ply)
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/operators/heat_laplacian.h>
#include <dlap/io/mesh_input.h>
#include <dlap/io/mesh_output.h>
#include <dlap/estimation/normal_estimation.h>
#include <dlap/applications/spectrum.h>
#include <dlap/surface/surface_functions.h>

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : "data";
  const std::string out = argc > 2 ? argv[2] : "tref-eigenfunctions.ply";
  try {
    //! [voxelize_mesh]
    // read_closed_mesh welds the file's quads, triangulates them and zips the tube's seam;
    // Mesh_shape is the inside test of the Gauss digitization (METHOD §1).
    const dlap::Mesh_shape trefoil(dlap::read_closed_mesh(data + "/tref.off"));
    const double h = 0.25;  // in the mesh's units: the tube's radius 0.98 is 4 voxels
    dlap::Digital_surface surface(dlap::gauss_digitize(trefoil, h));
    dlap::Surface_mesh& mesh = surface.mesh();  // the eigenfunctions become its face properties
    //! [voxelize_mesh]

    // The defaults R = 2 h^(1/3) and t = 0.1 h^(1/3) are for unit-sized shapes: set both here.
    dlap::estimate_normals(surface, dlap::Normal_estimator::ii, dlap::parameters::radius(2 * h));
    const dlap::Heat_laplacian L(surface, dlap::parameters::t(0.05));

    //! [eigenpairs]
    // Lanczos (Spectra) on the exact product with L_h: λ in ascending |λ|, φ_iᵀ M φ_j = δ_ij.
    dlap::Spectrum_options options;
    options.count = 8;
    const dlap::Eigenpairs e = dlap::heat_laplacian_eigenpairs(L, options);
    for (int i = 0; i < options.count; ++i) {
      auto phi = mesh.add_property_map<dlap::Face_index, double>("f:phi" + std::to_string(i)).first;
      for (dlap::Face_index f : mesh.faces()) phi[f] = e.vectors(Eigen::Index(f), i);
    }
    dlap::write_mesh(out, mesh, false, "dlap example mesh_eigenfunctions: eigenfunctions of L_h on tref.off");
    //! [eigenpairs]

    // Checks. The residual uses L_h's sparse matrix, summed pair by pair (not the solver's
    // convolution); the Dirichlet energy of the embedding, Σ_c ∫|∇_S x_c|², is twice the area.
    const Eigen::VectorXd& m = L.measures();
    const Eigen::MatrixXd gram = e.vectors.transpose() * m.asDiagonal() * e.vectors;
    const double orthonormality = (gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff();
    const Eigen::MatrixXd r = L.sparse_matrix() * e.vectors - e.vectors * e.values.asDiagonal();
    const double residual = (m.cwiseSqrt().asDiagonal() * r).colwise().norm().maxCoeff();  // M-norm
    const auto phi0 = e.vectors.col(0);
    const double spread = (phi0.maxCoeff() - phi0.minCoeff()) / phi0.cwiseAbs().maxCoeff();
    const Eigen::MatrixXd x = dlap::centroid_coordinates(surface);
    const double energy = -(x.transpose() * m.asDiagonal() * L.apply(x)).trace() / (2 * m.sum());
    std::printf("tref.off at h = %.2f: %zu surfels, area %.1f; L_h with t = %.2f (%s solver)\n", h, L.size(), m.sum(),
                L.t(), e.mode.c_str());
    for (int i = 1; i < options.count; ++i) std::printf("  λ%d = %.6f\n", i, e.values[i]);
    std::printf("|λ0| = %.0e, φ0 spread %.0e, max |φᵀMφ - I| = %.0e, max ‖L_h φ - λ φ‖_M = %.0e\n"
                "energy of x / (2 area) = %.4f; wrote %s\n",
                std::abs(e.values[0]), spread, orthonormality, residual, energy, out.c_str());
    // λ0 = 0, φ0 constant, λ1 < 0 (one component; measured -0.0505), then decreasing. The energy
    // ratio is 1.0002 here; t moves it by a few % (0.94 at t = 0.03, 1.08 at t = 0.08).
    bool ok = std::abs(e.values[0]) < 1e-8 && spread < 1e-6 && orthonormality < 1e-8 && residual < 1e-8 &&
              std::abs(energy - 1) < 0.05;
    for (int i = 1; i < options.count; ++i) ok = ok && e.values[i] <= (i == 1 ? -0.01 : e.values[i - 1]);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mesh_eigenfunctions: %s\n", e.what());
    return 2;
  }
}
