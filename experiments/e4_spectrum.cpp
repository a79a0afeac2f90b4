#include "experiments/e4_spectrum.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>

#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/support/errors.h"
#include "dlap/applications/geodesics.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/shapes/ground_truth.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/io/mesh_output.h"
#include "dlap/estimation/normal_estimation.h"
#include "dlap/applications/spectrum.h"
#include "dlap/support/progress.h"
#include "experiments/study_tools.h"

namespace dlap::experiments {
namespace {

namespace fs = std::filesystem;

std::string e4_number(double v, const char* format = "%.10g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

struct E4_row {
  double h;
  std::size_t surfels;
  std::string op, schedule;
  double t;  // NaN for L_COT
  int index, l;
  double eigenvalue, exact, rel_error, seconds;
  std::string mode;
  long operations;
  double kernel;  // λ_l(t) of the continuous Gaussian operator (L_h), NaN for L_COT
};

// A cluster: the 2l + 1 eigenvalues of degree l (complete ones only).
struct E4_cluster {
  double h;
  std::size_t surfels;
  std::string op, schedule;
  double t;
  int l;
  double mean, spread, exact, rel_error;
  double kernel, kernel_rel_error;  // λ_l(t) and |mean - λ_l(t)| / |λ_l(t)| (L_h), NaN for L_COT
};

// Geodesic distances from the vertex nearest the north pole, against the great circle, on the
// vertices at least 0.5 away (10 h at h = 0.05): the heat method in both modes and, on meshes
// small enough, the exact polyhedral distance.
struct E4_geodesic {
  double h;
  std::string mesh, method;
  std::size_t vertices;
  Distance_error error;
  double seconds;
};

// The schedules and the run of E4, on top of the options.
struct Spectrum_command : Spectrum_study {
  // t = c h^α for L_h: t = h is the test setting (biased by about +12t at l = 2);
  // t = 0.1 h^(1/3) is E1's default (α = 1/3 in the article's convergence range, but t
  // shrinks slowly); t = 0.1 h sends the bias to 0 fastest.
  struct Schedule {
    std::string label;
    double c, alpha;
  };
  const std::vector<Schedule> schedules{{"t=h", 1.0, 1.0}, {"t=0.1h^(1/3)", 0.1, 1.0 / 3.0}, {"t=0.1h", 0.1, 1.0}};

  std::vector<double> steps() const {
    if (!h_list.empty()) return h_list;
    if (quick) return {0.2, 0.1, 0.07};
    return {0.2, 0.1, 0.07, 0.05, 0.035};
  }

  static std::string csv_t(double t) { return std::isnan(t) ? std::string() : e4_number(t); }

  void write_tables(const fs::path& dir, const std::vector<E4_row>& rows, const std::vector<E4_cluster>& clusters,
                    const nlohmann::json& meta) const {
    write_atomically((dir / "e4.csv").string(), [&](const std::string& path) {
      std::ofstream csv(path);
      csv << "h,operator,schedule,t,index,l,eigenvalue,exact,rel_error,seconds,surfels,mode,operations,kernel_eigenvalue\n";
      for (const E4_row& r : rows)
        csv << e4_number(r.h) << ',' << r.op << ',' << r.schedule << ',' << csv_t(r.t) << ',' << r.index << ',' << r.l << ','
            << e4_number(r.eigenvalue) << ',' << e4_number(r.exact) << ',' << e4_number(r.rel_error, "%.6g") << ','
            << e4_number(r.seconds, "%.4g") << ',' << r.surfels << ',' << r.mode << ',' << r.operations << ','
            << csv_t(r.kernel) << '\n';
      if (!csv) throw Input_error("cannot write " + (dir / "e4.csv").string());
    });
    write_atomically((dir / "clusters.csv").string(), [&](const std::string& path) {
      std::ofstream csv(path);
      csv << "h,operator,schedule,t,l,mean,spread,exact,rel_error,surfels,kernel_eigenvalue,kernel_rel_error\n";
      for (const E4_cluster& c : clusters)
        csv << e4_number(c.h) << ',' << c.op << ',' << c.schedule << ',' << csv_t(c.t) << ',' << c.l << ','
            << e4_number(c.mean) << ',' << e4_number(c.spread, "%.4g") << ',' << e4_number(c.exact) << ','
            << e4_number(c.rel_error, "%.6g") << ',' << c.surfels << ',' << csv_t(c.kernel) << ','
            << (std::isnan(c.kernel_rel_error) ? std::string() : e4_number(c.kernel_rel_error, "%.6g")) << '\n';
      if (!csv) throw Input_error("cannot write " + (dir / "clusters.csv").string());
    });
    auto t_json = [](double t) { return std::isnan(t) ? nlohmann::json(nullptr) : nlohmann::json(t); };
    nlohmann::json j = meta;
    j["rows"] = nlohmann::json::array();
    for (const E4_row& r : rows)
      j["rows"].push_back({{"h", r.h}, {"operator", r.op}, {"schedule", r.schedule}, {"t", t_json(r.t)}, {"index", r.index},
                           {"l", r.l}, {"eigenvalue", r.eigenvalue}, {"exact", r.exact}, {"rel_error", r.rel_error},
                           {"seconds", r.seconds}, {"surfels", r.surfels}, {"mode", r.mode}, {"operations", r.operations},
                           {"kernel_eigenvalue", t_json(r.kernel)}});
    j["clusters"] = nlohmann::json::array();
    for (const E4_cluster& c : clusters)
      j["clusters"].push_back({{"h", c.h}, {"operator", c.op}, {"schedule", c.schedule}, {"t", t_json(c.t)}, {"l", c.l},
                               {"mean", c.mean}, {"spread", c.spread}, {"exact", c.exact}, {"rel_error", c.rel_error},
                               {"surfels", c.surfels}, {"kernel_eigenvalue", t_json(c.kernel)},
                               {"kernel_rel_error", t_json(c.kernel_rel_error)}});
    write_atomically((dir / "e4.json").string(), [&](const std::string& path) {
      std::ofstream file(path);
      file << j.dump(1) << '\n';
      if (!file) throw Input_error("cannot write " + (dir / "e4.json").string());
    });
  }

  static void write_geodesics(const fs::path& dir, const std::vector<E4_geodesic>& rows) {
    write_atomically((dir / "geodesics.csv").string(), [&](const std::string& path) {
      std::ofstream csv(path);
      csv << "h,mesh,method,vertices,max_rel_error,mean_rel_error,max_abs_error,mean_abs_error,points,seconds\n";
      for (const E4_geodesic& g : rows)
        csv << e4_number(g.h) << ',' << g.mesh << ',' << g.method << ',' << g.vertices << ','
            << e4_number(g.error.max_relative, "%.6g") << ',' << e4_number(g.error.mean_relative, "%.6g") << ','
            << e4_number(g.error.max_absolute, "%.6g") << ',' << e4_number(g.error.mean_absolute, "%.6g") << ','
            << g.error.points << ',' << e4_number(g.seconds, "%.4g") << '\n';
      if (!csv) throw Input_error("cannot write " + (dir / "geodesics.csv").string());
    });
  }

  // Heat method (direct, intrinsic Delaunay) and exact distances on the three meshes of one step.
  void geodesics(double h, const Digital_surface& digital_surface, const Sphere_shape& sphere, const Progress& progress,
                 std::vector<E4_geodesic>& out) const {
    const Surface_mesh digital = triangulated_copy(digital_surface.mesh());
    const Surface_mesh gamma = make_dual_triangulation(digital_surface);
    const Surface_mesh gamma_p = make_projected_dual_triangulation(digital_surface, [&](const Point_3& p) {
      const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
      return Point_3(q[0], q[1], q[2]);
    });
    const std::pair<const char*, const Surface_mesh*> meshes[] = {{"digital", &digital}, {"gamma", &gamma}, {"gamma-p", &gamma_p}};
    for (const auto& entry : meshes) {
      const std::string name = entry.first;  // not a structured binding: lambdas capture these
      const Surface_mesh* mesh = entry.second;
      const Vertex_index source = nearest_vertex(*mesh, Point_3(0, 0, 1));
      auto at = [&](Vertex_index v) {
        const Point_3& p = mesh->point(v);
        return Eigen::Vector3d(p.x(), p.y(), p.z());
      };
      std::vector<double> truth(mesh->number_of_vertices());
      for (Vertex_index v : mesh->vertices()) truth[std::size_t(v)] = great_circle_distance(at(v), at(source));
      std::string line = "  geodesics on " + name + ", mean rel error (d >= 0.5):";
      auto add = [&](const std::string& method, const std::vector<double>& d, double seconds) {
        out.push_back({h, name, method, mesh->number_of_vertices(), compare_distances(d, truth, 0.5), seconds});
        line += " " + method + " " + e4_number(out.back().error.mean_relative, "%.4f");
      };
      for (Heat_method_mode mode : {Heat_method_mode::direct, Heat_method_mode::intrinsic_delaunay}) {
        const double start = progress.seconds();
        std::vector<double> d(mesh->number_of_vertices());
        heat_method_distances(*mesh, source, CGAL::make_property_map(d), parameters::heat_method_mode(mode));
        add(mode == Heat_method_mode::direct ? "heat-direct" : "heat-idt", d, progress.seconds() - start);
      }
      if (mesh->number_of_vertices() <= exact_vertices) {
        const double start = progress.seconds();
        std::vector<double> d(mesh->number_of_vertices());
        exact_geodesic_distances(*mesh, source, CGAL::make_property_map(d));
        add("exact", d, progress.seconds() - start);
      }
      progress.step(line);
    }
  }

  // Rows and complete clusters of one operator at one step.
  void record(const Eigenpairs& e, double h, std::size_t n, const std::string& op, const std::string& schedule, double t,
              double seconds, std::vector<E4_row>& rows, std::vector<E4_cluster>& clusters) const {
    for (int i = 0; i < int(e.values.size()); ++i) {
      const int l = unit_sphere_eigenvalue_degree(i);
      const double exact = l == 0 ? 0.0 : -double(l) * double(l + 1);  // not -0
      // l = 0: the exact value is 0, the "relative" error is |λ| itself.
      const double error = l == 0 ? std::abs(e.values[i]) : std::abs(e.values[i] - exact) / std::abs(exact);
      const double kernel = std::isnan(t) ? t : unit_sphere_gaussian_kernel_eigenvalue(l, t);
      rows.push_back({h, n, op, schedule, t, i, l, e.values[i], exact, error, seconds, e.mode, e.operations, kernel});
    }
    for (int l = 1; (l + 1) * (l + 1) <= int(e.values.size()); ++l) {
      const Eigen::VectorXd cluster = e.values.segment(l * l, 2 * l + 1);
      const double exact = -double(l) * double(l + 1), mean = cluster.mean();
      const double kernel = std::isnan(t) ? t : unit_sphere_gaussian_kernel_eigenvalue(l, t);
      clusters.push_back({h, n, op, schedule, t, l, mean, cluster.maxCoeff() - cluster.minCoeff(), exact,
                          std::abs(mean - exact) / std::abs(exact), kernel, std::abs(mean - kernel) / std::abs(kernel)});
    }
  }

  int run() const {
    const std::vector<double> hs = steps();
    check_steps(hs, 0.5);
    if (count < 2) throw Input_error("--count must be at least 2");
    const fs::path dir = make_output_directory(out);

    const Progress progress(quiet);
    const Sphere_shape sphere;
    nlohmann::json meta = {{"experiment", "E4"},
                           {"description", "first eigenvalues of L_h (symmetric form, " + normals +
                                               " normals) and L_COT on Gamma, Gamma^P on the unit sphere vs -l(l+1) (METHOD §8)"},
                           {"shape", "sphere radius 1"},
                           {"count", count},
                           {"normals", normals},
                           {"h_list", hs},
                           {"rel_error", "|lambda - exact| / |exact|; for l = 0, |lambda|"}};
    meta["schedules"] = nlohmann::json::array();
    for (const Schedule& s : schedules) meta["schedules"].push_back({{"label", s.label}, {"c", s.c}, {"alpha", s.alpha}});

    std::vector<E4_row> rows;
    std::vector<E4_cluster> clusters;
    std::vector<E4_geodesic> geodesic_rows;
    Spectrum_options options;
    options.count = count;
    for (double h : hs) {
      Digital_surface surface(gauss_digitize(sphere, h));
      const std::size_t n = surface.number_of_surfels();
      if (std::size_t(count) >= n)
        throw Input_error("--count " + std::to_string(count) + " is too large for h = " + e4_number(h) + " (" +
                          std::to_string(n) + " surfels)");
      progress.step("h = " + e4_number(h) + ": " + std::to_string(n) + " surfels");
      if (normals == "ii")
        estimate_normals(surface, Normal_estimator::ii, parameters::length_scale(1.0).radius_k(2.0));  // the article's R
      else
        set_true_normals(surface, sphere);

      auto report = [&](const std::string& op, const std::string& schedule, double t, const Eigenpairs& e, double seconds) {
        record(e, h, n, op, schedule, t, seconds, rows, clusters);
        std::string line = "  " + op + (schedule.empty() ? "" : " " + schedule) + ":";
        for (Eigen::Index i = 1; i < std::min<Eigen::Index>(e.values.size(), 10); ++i) line += " " + e4_number(e.values[i], "%.4f");
        progress.step(line + " ... (" + e4_number(seconds, "%.2f") + " s, " + std::to_string(e.operations) + " " +
                      (e.mode == "cholesky" ? "products" : "solves") + ")");
      };
      for (const Schedule& s : schedules) {
        const double start = progress.seconds();
        const Heat_laplacian L(surface, parameters::length_scale(1.0).t_coefficient(s.c).alpha(s.alpha));
        const Eigenpairs e = heat_laplacian_eigenpairs(L, options);
        report("lh", s.label, L.t(), e, progress.seconds() - start);
      }
      for (const std::string op : {"cot", "cot-p"}) {
        const double start = progress.seconds();
        const Surface_mesh gamma = op == "cot" ? make_dual_triangulation(surface)
                                               : make_projected_dual_triangulation(surface, [&](const Point_3& p) {
                                                   const Eigen::Vector3d q = sphere.project(Eigen::Vector3d(p.x(), p.y(), p.z()));
                                                   return Point_3(q[0], q[1], q[2]);
                                                 });
        const Eigenpairs e = cotangent_eigenpairs(gamma, options);
        report(op, "", std::numeric_limits<double>::quiet_NaN(), e, progress.seconds() - start);
      }
      if (!no_geodesics) geodesics(h, surface, sphere, progress, geodesic_rows);
      // Rewritten after every step, so that an interrupted study keeps what it computed.
      write_tables(dir, rows, clusters, meta);
      if (!no_geodesics) write_geodesics(dir, geodesic_rows);
    }
    progress.step("wrote " + (dir / "e4.csv").string() + ", clusters.csv, e4.json" + (no_geodesics ? "" : " and geodesics.csv"));

    const std::string skipped = no_plot ? std::string("--no-plot") : run_plot_script("plot_e4.py", plot_script, dir, quiet);
    if (skipped.empty())
      progress.step("plotted " + (dir / "e4_*.png").string());
    else
      std::cerr << "dlap: warning: plot skipped: " << skipped << std::endl;

    // Summary: the cluster means at the finest step.
    const double finest = *std::min_element(hs.begin(), hs.end());
    if (json) {
      nlohmann::json summary = {{"out", dir.string()}, {"rows", rows.size()}, {"plotted", skipped.empty()}, {"h", finest}};
      if (!skipped.empty()) summary["plot_skipped"] = skipped;
      summary["clusters"] = nlohmann::json::array();
      for (const E4_cluster& c : clusters)
        if (c.h == finest)
          summary["clusters"].push_back({{"operator", c.op}, {"schedule", c.schedule}, {"l", c.l}, {"mean", c.mean},
                                         {"spread", c.spread}, {"rel_error", c.rel_error},
                                         {"kernel_eigenvalue", std::isnan(c.kernel) ? nlohmann::json(nullptr) : nlohmann::json(c.kernel)}});
      std::cout << summary.dump() << std::endl;
    } else {
      std::cout << "E4: mean of each eigenvalue cluster on the unit sphere at h = " << e4_number(finest)
                << " (exact -l(l+1); relative error)\n";
      std::cout << "operator  schedule        l  mean         spread     rel_error  kernel λ_l(t)  vs kernel\n";
      for (const E4_cluster& c : clusters) {
        if (c.h != finest) continue;
        char line[200];
        if (std::isnan(c.kernel))
          std::snprintf(line, sizeof line, "%-9s %-15s %d  %-11.5f  %-9.3g  %.4f\n", c.op.c_str(), "-", c.l, c.mean, c.spread,
                        c.rel_error);
        else
          std::snprintf(line, sizeof line, "%-9s %-15s %d  %-11.5f  %-9.3g  %.4f     %-11.5f    %.4f\n", c.op.c_str(),
                        c.schedule.c_str(), c.l, c.mean, c.spread, c.rel_error, c.kernel, c.kernel_rel_error);
        std::cout << line;
      }
      std::cout << "tables: " << (dir / "e4.csv").string() << ", " << (dir / "clusters.csv").string() << ", "
                << (dir / "e4.json").string() << "\n";
      std::cout << (skipped.empty() ? "plots: " + (dir / "e4_*.png").string() : "plots: skipped (" + skipped + ")") << "\n";
    }
    return 0;
  }
};

}  // namespace

int Spectrum_study::run() const { return Spectrum_command{{*this}}.run(); }

}  // namespace dlap::experiments
