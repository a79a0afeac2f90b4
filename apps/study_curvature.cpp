// dlap study curvature: experiment E3 of METHOD §8. The mean-curvature estimators of §7 on
// the Goursat surface (and the sphere, torus and ellipsoid): l∞ and mean error of Ĥ against
// H(ξ(ṡ)) vs h, the fitted rate γ, and a PLY of Ĥ_{L_h} on the Goursat surface to render.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "curvature_estimators.h"
#include "dlap/support/convergence.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/support/errors.h"
#include "dlap/shapes/implicit_shapes.h"
#include "dlap/io/mesh_output.h"
#include "dlap/estimation/normal_estimation.h"
#include "inputs.h"
#include "study_tools.h"

namespace dlap::cli {
namespace {

namespace fs = std::filesystem;

struct E3_row {
  std::string shape;
  double h;
  std::string estimator;
  std::size_t surfels;
  double linf, mean_error, seconds;
};

struct E3_gamma {
  std::string shape, estimator;
  double gamma_linf, gamma_mean;
  std::size_t points;
  double h_min, h_max;
};

struct Shape_plan {
  std::string name;
  std::unique_ptr<Implicit_shape> shape;
  std::vector<double> steps;
};

struct Curvature_study {
  std::vector<std::string> shapes{"goursat", "sphere", "torus", "ellipsoid"};
  std::vector<std::string> estimators;
  std::vector<double> goursat_steps, other_steps;
  bool quick = false;
  double radius_k = 2.0, goursat_radius_k = 3.0;
  double c = 0.5, goursat_c = 1.5;
  double picture_h = 0.2;
  std::string out = "doc/results/e3";
  std::string plot_script;
  bool no_plot = false;
  bool json = false;
  bool quiet = false;

  std::vector<std::string> chosen_estimators() const {
    return estimators.empty() ? curvature_estimator_names() : estimators;
  }

  std::vector<Shape_plan> plans() const {
    std::vector<Shape_plan> list;
    const std::vector<double> goursat = !goursat_steps.empty() ? goursat_steps
                                        : quick                ? std::vector<double>{0.5, 0.4, 0.3}
                                                               : std::vector<double>{0.5, 0.4, 0.3, 0.2, 0.15, 0.1};
    const std::vector<double> other = !other_steps.empty() ? other_steps
                                      : quick              ? std::vector<double>{0.1, 0.07, 0.05}
                                                           : std::vector<double>{0.1, 0.07, 0.05, 0.035, 0.025};
    for (const std::string& name : shapes) {
      if (name == "goursat")
        list.push_back({name, make_shape("goursat", {}), goursat});
      // The other shapes at a scale where R = 2 h^(1/3) and t = h^(1/2) fit their curvature.
      else if (name == "sphere")  // H = 0.5
        list.push_back({name, make_shape("sphere", {2.0}), other});
      else if (name == "torus")
        list.push_back({name, make_shape("torus", {2.0, 1.0}), other});
      else if (name == "ellipsoid")
        list.push_back({name, make_shape("ellipsoid", {2.0, 1.6, 1.2}), other});
      else
        throw Input_error("--shapes: unknown shape '" + name + "' (goursat, sphere, torus, ellipsoid)");
    }
    return list;
  }

  std::vector<E3_gamma> fit(const std::vector<E3_row>& rows) const {
    std::vector<E3_gamma> gammas;
    for (const std::string& shape : shapes)
      for (const std::string& e : chosen_estimators()) {
        std::vector<double> h, linf, mean;
        for (const E3_row& r : rows)
          if (r.shape == shape && r.estimator == e && r.linf > 0 && r.mean_error > 0)
            h.push_back(r.h), linf.push_back(r.linf), mean.push_back(r.mean_error);
        if (h.size() < 2) continue;
        gammas.push_back({shape, e, fitted_rate(h, linf), fitted_rate(h, mean), h.size(),
                          *std::min_element(h.begin(), h.end()), *std::max_element(h.begin(), h.end())});
      }
    return gammas;
  }

  static nlohmann::json gamma_json(const std::vector<E3_gamma>& gammas) {
    nlohmann::json list = nlohmann::json::array();
    for (const E3_gamma& g : gammas)
      list.push_back({{"shape", g.shape}, {"estimator", g.estimator}, {"gamma_linf", g.gamma_linf},
                      {"gamma_mean", g.gamma_mean}, {"points", g.points}, {"h_min", g.h_min}, {"h_max", g.h_max}});
    return list;
  }

  void write(const fs::path& dir, const std::vector<E3_row>& rows, const nlohmann::json& meta) const {
    const std::vector<E3_gamma> gammas = fit(rows);
    write_table(dir / "e3.csv", [&](std::ostream& csv) {
      csv << "shape,h,estimator,surfels,linf,mean_error,seconds\n";
      for (const E3_row& r : rows)
        csv << r.shape << ',' << number(r.h) << ',' << r.estimator << ',' << r.surfels << ',' << number(r.linf) << ','
            << number(r.mean_error) << ',' << number(r.seconds, "%.4g") << '\n';
    });
    write_table(dir / "gamma.csv", [&](std::ostream& csv) {
      csv << "shape,estimator,gamma_linf,gamma_mean,points,h_min,h_max\n";
      for (const E3_gamma& g : gammas)
        csv << g.shape << ',' << g.estimator << ',' << number(g.gamma_linf, "%.4f") << ','
            << number(g.gamma_mean, "%.4f") << ',' << g.points << ',' << number(g.h_min) << ',' << number(g.h_max)
            << '\n';
    });
    nlohmann::json j = meta;
    j["rows"] = nlohmann::json::array();
    for (const E3_row& r : rows)
      j["rows"].push_back({{"shape", r.shape}, {"h", r.h}, {"estimator", r.estimator}, {"surfels", r.surfels},
                           {"linf", r.linf}, {"mean_error", r.mean_error}, {"seconds", r.seconds}});
    j["gamma"] = gamma_json(gammas);
    write_table(dir / "e3.json", [&](std::ostream& file) { file << j.dump(1) << '\n'; });
  }

  int run() const {
    if (!(radius_k > 0) || !std::isfinite(radius_k)) throw Input_error("--radius-k must be a positive finite number");
    if (!(c > 0) || !std::isfinite(c) || !(goursat_c > 0) || !std::isfinite(goursat_c))
      throw Input_error("--c and --goursat-c must be positive finite numbers");
    if (!(goursat_radius_k > 0) || !std::isfinite(goursat_radius_k))
      throw Input_error("--goursat-radius-k must be a positive finite number");
    for (const std::string& e : chosen_estimators()) check_curvature_parameters(e, {});
    const std::vector<Shape_plan> list = plans();
    for (const Shape_plan& plan : list) check_steps(plan.steps, 1.0, plan.name == "goursat" ? "--goursat-h" : "--h-list");
    const fs::path dir = make_output_directory(out);
    const Progress progress(quiet || json);
    const nlohmann::json meta = {{"experiment", "E3"},
                                 {"description", "mean curvature estimators (METHOD §7) against H(ξ(ṡ))"},
                                 {"normals", "ii"},
                                 {"radius_k", radius_k},
                                 {"goursat_radius_k", goursat_radius_k},
                                 {"c", c},
                                 {"goursat_c", goursat_c},
                                 {"shapes", "goursat (METHOD §7), sphere r 2, torus 2 1, ellipsoid 2 1.6 1.2"},
                                 {"estimator_defaults", "lh: t = c h^(1/3); ii: R = K h^(1/3); jet, cnc, icnc, rloc: h^(1/3)"}};
    std::vector<E3_row> rows;
    for (const Shape_plan& plan : list) {
      Curvature_parameters parameters;
      parameters.radius_k = plan.name == "goursat" ? goursat_radius_k : radius_k;
      parameters.c = plan.name == "goursat" ? goursat_c : c;
      for (double h : plan.steps) {
        Digital_surface surface(gauss_digitize(*plan.shape, h));
        Surface_mesh& mesh = surface.mesh();  // carries Ĥ_II and the estimates
        const std::size_t n = surface.number_of_surfels();
        auto normal_map = mesh.add_property_map<Face_index, Vector_3>("f:ii_normal").first;
        auto ii_map = mesh.add_property_map<Face_index, double>(ii_mean_curvature_property).first;
        const double ii_start = progress.seconds();
        const II_summary ii =
            estimate_ii_normals(surface, normal_map, ii_map, parameters::radius_k(*parameters.radius_k));
        const double ii_seconds = progress.seconds() - ii_start;
        surface.set_normals(normal_map, {"ii", ii.radius, ii.fallbacks});
        progress.step(plan.name + ", h = " + number(h) + ": " + std::to_string(n) + " surfels, II normals in " +
                      number(ii_seconds, "%.2f") + " s");
        std::string line = "  linf";
        for (const std::string& estimator : chosen_estimators()) {
          const double start = progress.seconds();
          auto H = mesh.add_property_map<Face_index, double>("f:mean_curvature").first;
          estimate_mean_curvature(estimator, surface, parameters, H);
          // II's time is that of its normals; the others start from the II normals.
          const double seconds = progress.seconds() - start + (estimator == "ii" ? ii_seconds : 0.0);
          const bool picture = plan.name == "goursat" && estimator == "lh" && std::abs(h - picture_h) < 1e-12;
          const Curvature_error e = curvature_error(surface, *plan.shape, H, picture);
          rows.push_back({plan.name, h, estimator, n, e.linf, e.mean, seconds});
          line += " " + estimator + " " + number(e.linf, "%.3g");
          if (picture) {
            // Ĥ_{L_h} on the Goursat surface, for the E3 picture (scripts/plot_e3.py renders it).
            Surface_mesh copy = mesh;
            for (const char* name : {"f:mu", ii_mean_curvature_property})
              if (auto m = copy.property_map<Face_index, double>(name); m.second) copy.remove_property_map(m.first);
            write_mesh((dir / "goursat_lh.ply").string(), copy, false,
                       "dlap study curvature: Ĥ_{L_h} on the Goursat surface, h = " + number(h));
          }
          for (const char* name : {"f:truth", "f:error"})
            if (auto m = mesh.property_map<Face_index, double>(name); m.second) mesh.remove_property_map(m.first);
          mesh.remove_property_map(H);
        }
        progress.step(line);
        write(dir, rows, meta);
      }
    }
    write(dir, rows, meta);
    const std::vector<E3_gamma> gammas = fit(rows);
    progress.step("wrote " + (dir / "e3.csv").string() + ", e3.json and gamma.csv");
    std::string skipped = no_plot ? "--no-plot" : run_plot_script("plot_e3.py", plot_script, dir, quiet || json);
    if (skipped.empty())
      progress.step("plotted " + (dir / "e3_*.png").string());
    else
      std::cerr << "dlap: warning: plot skipped: " << skipped << std::endl;
    if (json) {
      nlohmann::json summary = {{"out", dir.string()}, {"rows", rows.size()}, {"plotted", skipped.empty()},
                                {"gamma", gamma_json(gammas)}};
      if (!skipped.empty()) summary["plot_skipped"] = skipped;
      std::cout << summary.dump() << std::endl;
      return 0;
    }
    std::cout << "E3: fitted rate gamma of |Ĥ - H| ~ h^gamma\n";
    std::cout << "shape      estimator  gamma_linf  gamma_mean  linf at h_min  mean at h_min\n";
    for (const E3_gamma& g : gammas) {
      double linf = 0, mean = 0;
      for (const E3_row& r : rows)
        if (r.shape == g.shape && r.estimator == g.estimator && r.h == g.h_min) linf = r.linf, mean = r.mean_error;
      char text[200];
      std::snprintf(text, sizeof text, "%-10s %-10s %10.3f  %10.3f  %13.4g  %13.4g\n", g.shape.c_str(),
                    g.estimator.c_str(), g.gamma_linf, g.gamma_mean, linf, mean);
      std::cout << text;
    }
    std::cout << "tables: " << (dir / "e3.csv").string() << ", " << (dir / "e3.json").string() << ", "
              << (dir / "gamma.csv").string() << "\n"
              << (skipped.empty() ? "plots: " + (dir / "e3_*.png").string() : "plots: skipped (" + skipped + ")") << "\n";
    return 0;
  }
};

}  // namespace

Command add_curvature_study(CLI::App& study) {
  auto e3 = std::make_shared<Curvature_study>();
  CLI::App* sub = study.add_subcommand(
      "curvature", "E3: l∞ and mean error of the mean-curvature estimators of METHOD §7 on the Goursat surface, "
                   "a sphere of radius 2, the torus and the ellipsoid; fitted rates, plots, Ĥ_{L_h} picture");
  sub->add_option("--shapes", e3->shapes, "shapes (default goursat sphere torus ellipsoid)")->delimiter(',');
  sub->add_option("--estimators", e3->estimators, "estimators (default all):" + curvature_estimator_help())
      ->delimiter(',');
  sub->add_option("--goursat-h", e3->goursat_steps, "Goursat grid steps (default 0.5 0.4 0.3 0.2 0.15 0.1)")
      ->delimiter(',');
  sub->add_option("--h-list", e3->other_steps, "grid steps of the other shapes (default 0.1 0.07 0.05 0.035 0.025)")
      ->delimiter(',');
  sub->add_flag("--quick", e3->quick, "Goursat h in 0.5 0.4 0.3, the others in 0.1 0.07 0.05");
  sub->add_option("--radius-k", e3->radius_k, "II radius R = K h^(1/3) but on the Goursat surface")->capture_default_str();
  sub->add_option("--c", e3->c, "lh: t = c h^(1/3) but on the Goursat surface")->capture_default_str();
  sub->add_option("--goursat-c", e3->goursat_c, "lh: c on the Goursat surface (its smallest radius of curvature is about 2.5)")
      ->capture_default_str();
  sub->add_option("--goursat-radius-k", e3->goursat_radius_k, "II radius K on the Goursat surface (DGtal's reference: 3)")
      ->capture_default_str();
  sub->add_option("--picture-h", e3->picture_h, "h of the Goursat PLY goursat_lh.ply (Ĥ_{L_h})")->capture_default_str();
  sub->add_option("--out", e3->out, "output directory (e3.csv, e3.json, gamma.csv, e3_*.png)")->capture_default_str();
  sub->add_option("--plot-script", e3->plot_script, "the plotting script (default: scripts/plot_e3.py of the source tree)");
  sub->add_flag("--no-plot", e3->no_plot, "write the tables only");
  sub->add_flag("--json", e3->json, "print one JSON object (the fitted rates) instead of the table");
  sub->add_flag("-q,--quiet", e3->quiet, "no progress lines on stderr");
  return [e3, sub]() { return sub->parsed() ? e3->run() : -1; };
}

}  // namespace dlap::cli
