// dlap study comparison: experiment E2 of METHOD §8. L_h and the operators of §6 on the unit
// sphere, u in {z, x^2, e^x}, t = r = c h^(1/3) (c = 1 as in §6), II normals; l∞ and mean
// error at each operator's sites against Δ_S u at ξ(site), and the fitted rate γ.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "dlap/shapes/ambient_functions.h"
#include "dlap/support/convergence.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/volume/digitization.h"
#include "dlap/support/errors.h"
#include "dlap/shapes/ground_truth.h"
#include "dlap/estimation/normal_estimation.h"
#include "inputs.h"
#include "operators.h"
#include "study_tools.h"

namespace dlap::cli {
namespace {

namespace fs = std::filesystem;

struct E2_row {
  double h;
  std::string op, u, sites;
  std::size_t surfels, points;
  double t, r, linf, mean_error, seconds;
};

struct E2_gamma {
  std::string op, u;
  double gamma_linf, gamma_mean;
  std::size_t points;
  double h_min, h_max;
};

struct Comparison_command {
  std::vector<double> h_list;
  bool quick = false;
  std::vector<std::string> operators;
  double c = 1.0;
  double mesh_min_h = 0.02;
  bool area_weighted = false;
  std::string out = "doc/results/e2";
  std::string plot_script;
  bool no_plot = false;
  bool json = false;
  bool quiet = false;

  const std::vector<std::string> functions{"z", "x2", "ex"};

  std::vector<double> steps() const {
    if (!h_list.empty()) return h_list;
    if (quick) return {0.1, 0.07, 0.05};
    return {0.1, 0.07, 0.05, 0.035, 0.025, 0.02};
  }

  std::vector<std::string> chosen_operators() const { return operators.empty() ? operator_names() : operators; }

  std::vector<E2_gamma> fit(const std::vector<E2_row>& rows) const {
    std::vector<E2_gamma> gammas;
    for (const std::string& op : chosen_operators())
      for (const std::string& u : functions) {
        std::vector<double> h, linf, mean;
        for (const E2_row& r : rows)
          if (r.op == op && r.u == u && r.linf > 0 && r.mean_error > 0)
            h.push_back(r.h), linf.push_back(r.linf), mean.push_back(r.mean_error);
        if (h.size() < 2) continue;
        gammas.push_back({op, u, fitted_rate(h, linf), fitted_rate(h, mean), h.size(),
                          *std::min_element(h.begin(), h.end()), *std::max_element(h.begin(), h.end())});
      }
    return gammas;
  }

  void write(const fs::path& dir, const std::vector<E2_row>& rows, const std::vector<E2_gamma>& gammas,
             const nlohmann::json& meta) const {
    write_table(dir / "e2.csv", [&](std::ostream& csv) {
      csv << "h,operator,u,sites,surfels,points,t,r,linf,mean_error,seconds\n";
      for (const E2_row& r : rows)
        csv << number(r.h) << ',' << r.op << ',' << r.u << ',' << r.sites << ',' << r.surfels << ',' << r.points << ','
            << number(r.t) << ',' << number(r.r) << ',' << number(r.linf) << ',' << number(r.mean_error) << ','
            << number(r.seconds, "%.4g") << '\n';
    });
    write_table(dir / "gamma.csv", [&](std::ostream& csv) {
      csv << "operator,u,gamma_linf,gamma_mean,points,h_min,h_max\n";
      for (const E2_gamma& g : gammas)
        csv << g.op << ',' << g.u << ',' << number(g.gamma_linf, "%.4f") << ',' << number(g.gamma_mean, "%.4f") << ','
            << g.points << ',' << number(g.h_min) << ',' << number(g.h_max) << '\n';
    });
    nlohmann::json j = meta;
    j["rows"] = nlohmann::json::array();
    for (const E2_row& r : rows)
      j["rows"].push_back({{"h", r.h}, {"operator", r.op}, {"u", r.u}, {"sites", r.sites}, {"surfels", r.surfels},
                           {"points", r.points}, {"t", r.t}, {"r", r.r}, {"linf", r.linf},
                           {"mean_error", r.mean_error}, {"seconds", r.seconds}});
    j["gamma"] = gamma_json(gammas);
    write_table(dir / "e2.json", [&](std::ostream& file) { file << j.dump(1) << '\n'; });
  }

  static nlohmann::json gamma_json(const std::vector<E2_gamma>& gammas) {
    nlohmann::json list = nlohmann::json::array();
    for (const E2_gamma& g : gammas)
      list.push_back({{"operator", g.op}, {"u", g.u}, {"gamma_linf", g.gamma_linf}, {"gamma_mean", g.gamma_mean},
                      {"points", g.points}, {"h_min", g.h_min}, {"h_max", g.h_max}});
    return list;
  }

  int run() const {
    const std::vector<double> hs = steps();
    check_steps(hs, 0.5);
    if (!(c > 0) || !std::isfinite(c)) throw Input_error("--c must be a positive finite number");
    for (const std::string& op : operators)
      if (std::find(operator_names().begin(), operator_names().end(), op) == operator_names().end())
        throw Input_error("--operators: unknown operator '" + op + "'");
    const fs::path dir = make_output_directory(out);

    const Progress progress(quiet || json);
    const Sphere_shape sphere;
    const Projection xi = [&sphere](const Eigen::Vector3d& x) { return sphere.project(x); };
    std::vector<std::unique_ptr<Ambient_function>> us;
    for (const std::string& name : functions) us.push_back(make_ambient_function(name));
    const nlohmann::json meta = {{"experiment", "E2"},
                                 {"description", "L_h against the operators of METHOD §6 on the unit sphere"},
                                 {"shape", "sphere radius 1"},
                                 {"normals", "ii"},
                                 {"t", "c h^(1/3)"},
                                 {"r", "h^(1/3)"},
                                 {"c", c},
                                 {"combi_scale", "1/h^2"},
                                 {"rloc_weights", area_weighted ? "area" : "uniform"},
                                 {"h_list", hs}};

    std::vector<E2_row> rows;
    for (double h : hs) {
      Digital_surface surface(gauss_digitize(sphere, h));
      const std::size_t n = surface.number_of_surfels();
      estimate_normals(surface, Normal_estimator::ii);
      progress.step("h = " + number(h) + ": " + std::to_string(n) + " surfels, II normals");

      Operator_parameters parameters;
      parameters.t = c * std::cbrt(h);
      parameters.r = std::cbrt(h);
      parameters.area_weighted = area_weighted;
      for (const std::string& op : chosen_operators()) {
        if (op.rfind("mesh", 0) == 0 && h < mesh_min_h) {
          progress.step("  " + op + ": skipped below h = " + number(mesh_min_h) + " (--mesh-min-h)");
          continue;
        }
        const double start = progress.seconds();
        const Surface_operator L(op, surface, xi, parameters);
        const Eigen::MatrixXd& sites = L.sites();
        Eigen::MatrixXd f(sites.rows(), Eigen::Index(us.size())), truth(sites.rows(), Eigen::Index(us.size()));
        for (Eigen::Index i = 0; i < sites.rows(); ++i) {
          const Eigen::Vector3d p = sphere.project(sites.row(i).transpose());
          for (std::size_t k = 0; k < us.size(); ++k) {
            f(i, Eigen::Index(k)) = us[k]->value(p);
            truth(i, Eigen::Index(k)) = laplace_beltrami(sphere, *us[k], p);
          }
        }
        const Eigen::MatrixXd lu = L.apply(f);
        const double seconds = progress.seconds() - start;
        std::string line = "  " + op + ": linf";
        for (std::size_t k = 0; k < us.size(); ++k) {
          const Eigen::VectorXd error = (lu.col(Eigen::Index(k)) - truth.col(Eigen::Index(k))).cwiseAbs();
          rows.push_back({h, op, functions[k], L.on_pointels() ? "pointels" : "surfels", n, std::size_t(sites.rows()),
                          parameters.t, parameters.r, error.maxCoeff(), error.mean(), seconds});
          line += " " + functions[k] + " " + number(error.maxCoeff(), "%.3g");
        }
        progress.step(line + " (" + number(seconds, "%.2f") + " s)");
      }
      // Rewritten after every step, so that an interrupted study keeps what it computed.
      write(dir, rows, fit(rows), meta);
    }
    const std::vector<E2_gamma> gammas = fit(rows);
    write(dir, rows, gammas, meta);
    progress.step("wrote " + (dir / "e2.csv").string() + ", e2.json and gamma.csv");
    const std::string skipped = no_plot ? "--no-plot" : run_plot_script("plot_e2.py", plot_script, dir, quiet || json);
    if (skipped.empty())
      progress.step("plotted " + (dir / "e2_*.png").string());
    else
      std::cerr << "dlap: warning: plot skipped: " << skipped << std::endl;

    if (json) {
      nlohmann::json summary = {{"out", dir.string()}, {"rows", rows.size()}, {"plotted", skipped.empty()},
                                {"gamma", gamma_json(gammas)}};
      if (!skipped.empty()) summary["plot_skipped"] = skipped;
      std::cout << summary.dump() << std::endl;
      return 0;
    }
    std::cout << "E2: fitted rate gamma of err ~ h^gamma on the unit sphere (h from " << number(hs.back()) << " to "
              << number(hs.front()) << "), t = r = " << number(c, "%g") << " h^(1/3)\n";
    std::cout << "operator  u    gamma_linf  gamma_mean  linf at h_min\n";
    for (const E2_gamma& g : gammas) {
      double last = 0;
      for (const E2_row& r : rows)
        if (r.op == g.op && r.u == g.u && r.h == g.h_min) last = r.linf;
      char line[160];
      std::snprintf(line, sizeof line, "%-9s %-4s %10.3f  %10.3f  %.3g\n", g.op.c_str(), g.u.c_str(), g.gamma_linf,
                    g.gamma_mean, last);
      std::cout << line;
    }
    std::cout << "tables: " << (dir / "e2.csv").string() << ", " << (dir / "e2.json").string() << ", "
              << (dir / "gamma.csv").string() << "\n"
              << (skipped.empty() ? "plots: " + (dir / "e2_*.png").string() : "plots: skipped (" + skipped + ")") << "\n";
    return 0;
  }
};

}  // namespace

Command add_comparison_study(CLI::App& study) {
  auto e2 = std::make_shared<Comparison_command>();
  CLI::App* sub = study.add_subcommand(
      "comparison", "E2: l∞ and mean error of L_h and of the operators of METHOD §6 on the unit sphere, u in "
                    "{z, x2, ex}, t = r = c h^(1/3); fitted rates and one plot per u");
  sub->add_option("--h-list", e2->h_list, "grid steps (default 0.1 0.07 0.05 0.035 0.025 0.02)")->delimiter(',');
  sub->add_flag("--quick", e2->quick, "h in 0.1 0.07 0.05");
  sub->add_option("--operators", e2->operators, "the operators (default all):" + operator_help())->delimiter(',');
  sub->add_option("--c", e2->c, "t = c h^(1/3) for lh, mesh and mesh-p (METHOD §6: c = 1)")->capture_default_str();
  sub->add_flag("--area-weighted", e2->area_weighted, "rloc, rloc-p: area-weighted normalisation of Φ");
  sub->add_option("--mesh-min-h", e2->mesh_min_h, "skip L_MESH (all pairs, O(n^2)) below this h")->capture_default_str();
  sub->add_option("--out", e2->out, "output directory (e2.csv, e2.json, gamma.csv, e2_*.png)")->capture_default_str();
  sub->add_option("--plot-script", e2->plot_script, "the plotting script (default: scripts/plot_e2.py of the source tree)");
  sub->add_flag("--no-plot", e2->no_plot, "write the tables only");
  sub->add_flag("--json", e2->json, "print one JSON object (the fitted rates) instead of the table");
  sub->add_flag("-q,--quiet", e2->quiet, "no progress lines on stderr");
  return [e2, sub]() { return sub->parsed() ? e2->run() : -1; };
}

}  // namespace dlap::cli
