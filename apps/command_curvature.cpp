// dlap curvature: mean curvature of ∂_h M (METHOD §7) by one of several estimators, written
// as a face property of a PLY surface; compared with the true H(ξ(ṡ)) for implicit shapes.
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <utility>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "curvature_estimators.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/support/errors.h"
#include "dlap/io/mesh_output.h"
#include "dlap/io/slab_ply.h"
#include "dlap/operators/heat_laplacian.h"
#include "dlap/applications/mean_curvature.h"
#include "dlap/support/resources.h"
#include "dlap/support/scale_rules.h"
#include "dlap/volume/bricks.h"
#include "dlap/estimation/local_scales.h"
#include "dlap/estimation/normal_estimation.h"
#include "inputs.h"
#include "processes.h"
#include "reports.h"
#include "slabs.h"

namespace dlap::cli {
namespace {

// The face property of the output mesh that holds Ĥ_II (it comes with the II normals).
constexpr const char* ii_mean_curvature_property = "f:ii_mean_curvature";

struct Curvature_command {
  Input_options input;
  Output_options output;
  Curvature_flags flags;
  std::string estimator = "icnc";  // the best measured on real scans, phantoms and shapes (doc/benchmarks.md)
  std::string normals = "ii";
  std::string normal_repair = "on";       // --normal-repair: the II normals' repair of thin parts
  std::string kernel_coherence = "auto";  // lh: auto (within kernel_coherence_budget_seconds), on, off
  std::string sheet_kernel = "off";       // lh: on sums the kernel over each surfel's own sheet where it is incoherent
  std::string brick = "auto";             // --brick: auto, off or voxel layers per slab
  bool ascii = false;

  int run() const {
    flags.check(estimator);
    require_ply_output(output.output, "the mean curvatures");
    if (estimator != "lh")
      reject_flags(input, {"--t", "--c", "--alpha", "--convolution", "--kernel-coherence", "--sheet-kernel"},
                   "they set L_h of --estimator lh");
    if (sheet_kernel == "on" && kernel_coherence == "off")
      throw Input_error("--sheet-kernel on sums the kernel over the sheet where its coherence is low: it needs "
                        "--kernel-coherence auto or on");
    if (estimator == "lh" || estimator == "ii")
      reject_flags(input, {"--radius"}, "the neighbourhood radius of jet, cnc, icnc and rloc");
    if (estimator != "ii" && normals != "ii")
      reject_flags(input, {"--radius-k"}, "the II radius of --estimator ii and --normals ii");
    if (normals != "ii") reject_flags(input, {"--normal-repair"}, "the repair of --normals ii");
    const Progress progress(output.quiet);
    Slab_plan plan;
    plan.reason = "--brick off";
    // An image file is read slab by slab, each slab its own box of the file, when the whole
    // volume and its surface would not fit (or --brick N asks for slabs).
    bool planned = false;
    if (brick != "off" && normals != "true") {
      if (const std::optional<Image_boxes> image = open_image_boxes(input); image && slab_refusal(image->first.volume).empty()) {
        if (const std::optional<int> done = run_if_slabs(image->first, Slab_source(*image), progress, plan)) return *done;
        planned = true;
      }
    }
    Loaded_input in = load_input(input, progress);
    if (normals == "true" && !in.shape && !in.mesh)
      throw Input_error("--normals true needs a known surface (implicit shape, formula or mesh input)");
    const std::string refusal = slab_refusal(in.volume);
    if (brick != "auto" && brick != "off" && !refusal.empty()) throw Input_error("--brick " + brick + ": " + refusal);
    if (!planned && brick != "off" && refusal.empty()) {
      if (const std::optional<int> done = run_if_slabs(in, Slab_source(in.volume), progress, plan)) return *done;
    } else if (!refusal.empty()) {
      plan.reason = "no slabs: " + refusal;
    }
    if (processes().rank != 0) return 0;  // one surface, computed by rank 0
    Digital_surface surface(std::move(in.volume), surface_options(input));
    Surface_mesh& mesh = surface.mesh();  // carries the output face properties
    const std::size_t n = surface.number_of_surfels();
    progress.step("built the digital surface: " + std::to_string(n) + " surfels");
    nlohmann::json summary = start_summary(in, surface.sampling_step(), n);
    report_slab_plan(summary, plan);
    if (processes().distributed())
      add_warning(summary, "one surface, no slabs: ranks 1 to " + std::to_string(processes().size - 1) +
                               " had nothing to do (--brick N shares slabs of N layers among the ranks)");
    const Mean_curvature_parameters parameters =
        flags.resolve(surface.sampling_step(), report_length_scale(summary, input, surface));
    const double start = progress.seconds();
    const Estimate e = estimate(surface, in, parameters, kernel_coherence_choice(), progress);
    summary.update(e.report);
    if (estimator == "lh") report_kernel_coherence(summary, n, kernel_coherence);
    report_normals(summary, surface);
    report_radii(summary, surface.sampling_step(), largest_extent(surface));
    finish_timing(summary, progress, start);
    add_truth(surface, in);
    const Owned_values values = owned_values(mesh, 0, n);
    add_values(summary, values, in.shape != nullptr);
    if (!output.output.empty()) {
      write_mesh(output.output, mesh, ascii, output_comment(in));
      summary["output"] = output.output;
      progress.step("wrote " + output.output);
    }
    print_summary(summary, output);
    return 0;
  }

 private:
  // What estimate() gives besides the face properties: the estimator's report.
  struct Estimate {
    nlohmann::json report;
  };
  // Sums over a run of faces (the owned ones of a slab, or all).
  struct Owned_values {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    double linf = 0, error_sum = 0, truth_sum = 0;
    std::size_t faces = 0, massless = 0, incoherent = 0;
    double least_coherence = 1.0;
    // The estimator's own counts (ii's fallbacks, cnc's degenerate and small balls), over the
    // slab's read box: a halo surfel is counted by every slab that reads it.
    std::size_t estimator_fallbacks = 0, degenerate_balls = 0, small_area_balls = 0;
    // Local scales: the owned surfels at each local length ℓ, and the passes that chose them.
    std::map<double, std::size_t> local_lengths;
    std::size_t local_scale_passes = 0;
    void add(const Owned_values& o) {
      for (const auto& [l, count] : o.local_lengths) local_lengths[l] += count;
      local_scale_passes = std::max(local_scale_passes, o.local_scale_passes);
      lo = std::min(lo, o.lo), hi = std::max(hi, o.hi), linf = std::max(linf, o.linf);
      error_sum += o.error_sum, truth_sum += o.truth_sum, faces += o.faces, massless += o.massless;
      incoherent += o.incoherent, least_coherence = std::min(least_coherence, o.least_coherence);
      estimator_fallbacks += o.estimator_fallbacks, degenerate_balls += o.degenerate_balls;
      small_area_balls += o.small_area_balls;
    }
    void count_report(const nlohmann::json& report) {
      estimator_fallbacks = report.value("fallbacks", std::size_t(0));
      degenerate_balls = report.value("degenerate_balls", std::size_t(0));
      small_area_balls = report.value("small_area_balls", std::size_t(0));
    }
  };

  std::optional<bool> kernel_coherence_choice() const {
    if (estimator == "lh" && sheet_kernel == "on") return true;
    if (estimator != "lh" || kernel_coherence == "auto") return std::nullopt;
    return kernel_coherence == "on";
  }

  // The estimators that read balls take each surfel's local length (--length-scale auto), and
  // their II normals with them; lh and rloc keep one L.
  bool at_local_scales() const {
    return normals == "ii" && local_scales(input) &&
           (estimator == "cnc" || estimator == "icnc" || estimator == "ii" || estimator == "jet");
  }

  std::string output_comment(const Loaded_input& in) const { return "dlap curvature (" + estimator + "): " + in.description; }

  nlohmann::json start_summary(const Loaded_input& in, double h, std::size_t n) const {
    nlohmann::json summary = {{"input", in.description}, {"h", h}, {"surfels", n}, {"estimator", estimator},
                              {"normals", normals}};
    report_input_geometry(summary, in);
    if (!in.shape && !in.mesh)
      summary["units"] = !in.length_unit.empty() ? "1/" + in.length_unit + " (the file's unit)"
                         : h == 1 ? std::string("1/voxel (the file gives no voxel size; --spacing sets one)")
                                  : "1/length, in the unit of the voxel size h = " + nlohmann::json(h).dump();
    return summary;
  }

  // The normals, then Ĥ of the estimator into the face property f:mean_curvature (with
  // f:ii_mean_curvature, f:kernel_coherence, f:truth and f:error where they apply).
  Estimate estimate(Digital_surface& surface, const Loaded_input& in, const Mean_curvature_parameters& parameters,
                    std::optional<bool> coherence, const Progress& progress) const {
    Surface_mesh& mesh = surface.mesh();
    Estimate e;
    // The normals orient every estimator (and give μ for lh); II normals come with Ĥ_II at
    // their radius (K = 1.5 by default; the ii estimator's own default is K = 2).
    if (at_local_scales()) {
      // Local scales: the normals and Ĥ_II at each surfel's own ball.
      Named_parameters ii = parameters::length_scale(*parameters.length_scale).normal_repair(normal_repair == "on");
      if (parameters.radius_k) ii = ii.radius_k(*parameters.radius_k);
      std::vector<double> ii_values;
      estimate_normals_at_local_scales(surface, ii.callback(progress.percent("II normals")), 1, &ii_values);
      auto ii_map = mesh.add_property_map<Face_index, double>(ii_mean_curvature_property).first;
      for (std::size_t i = 0; i < ii_values.size(); ++i) ii_map[Digital_surface::face(i)] = ii_values[i];
      e.report["ii_radius"] = surface.normals_info().radius;
      add_normal_repair_properties(surface);
    } else if (normals == "ii") {
      Named_parameters ii = parameters::length_scale(*parameters.length_scale).normal_repair(normal_repair == "on");
      if (parameters.radius_k) ii = ii.radius_k(*parameters.radius_k);
      auto ii_normals = mesh.add_property_map<Face_index, Vector_3>("f:ii_normal").first;
      auto ii_map = mesh.add_property_map<Face_index, double>(ii_mean_curvature_property).first;
      const II_summary s = estimate_ii_normals(surface, ii_normals, ii_map, ii.callback(progress.percent("II normals")));
      e.report["ii_radius"] = s.radius;
      surface.set_normals(ii_normals, ii_normals_info(s));
      record_normal_repairs(surface, s);
      mesh.remove_property_map(ii_normals);
      add_normal_repair_properties(surface);
    } else {
      estimate_chosen_normals(surface, normals, in, {}, *parameters.length_scale, progress);
    }
    progress.step("estimated " + normals + " normals and the surfel measures");

    auto H = mesh.add_property_map<Face_index, double>("f:mean_curvature").first;
    // Ĥ_II of the normals' pass serves --estimator ii when it is at ii's radius (--radius-k
    // given: both use it); otherwise ii runs its own pass at K = 2.
    Mean_curvature_parameters with_ii = parameters;
    if (auto ii_map = mesh.property_map<Face_index, double>(ii_mean_curvature_property); ii_map.second && parameters.radius_k)
      with_ii.ii_mean_curvature = ii_map.first;
    if (estimator == "lh") with_ii.kernel_coherence = coherence, with_ii.sheet_kernel = sheet_kernel == "on";
    if (estimator == "lh" && coherence != false)
      with_ii.kernel_coherence_map = mesh.add_property_map<Face_index, double>("f:kernel_coherence").first;
    add_report(e.report, estimate_mean_curvature(estimator, surface, with_ii, H));
    if (with_ii.kernel_coherence_map && !e.report["kernel_coherence_checked"].get<bool>())
      mesh.remove_property_map(*with_ii.kernel_coherence_map);
    // Ĥ_II comes for free with the II normals: kept in the output for comparison, except where
    // it is the estimate itself (then it is mean_curvature).
    if (estimator == "ii" || normals != "ii")
      if (auto ii_map = mesh.property_map<Face_index, double>(ii_mean_curvature_property); ii_map.second)
        mesh.remove_property_map(ii_map.first);
    return e;
  }

  // The true H and the error of the estimate as face properties f:truth and f:error (implicit shapes).
  static void add_truth(Digital_surface& surface, const Loaded_input& in) {
    if (!in.shape) return;
    Surface_mesh& mesh = surface.mesh();
    mean_curvature_error(surface, *in.shape, mesh.property_map<Face_index, double>("f:mean_curvature").first,
                         mesh.add_property_map<Face_index, double>("f:truth").first,
                         mesh.add_property_map<Face_index, double>("f:error").first);
  }

  // Extremes of Ĥ, errors against the truth, massless and incoherent surfels over faces [f0, f1).
  Owned_values owned_values(const Surface_mesh& mesh, std::size_t f0, std::size_t f1) const {
    Owned_values v;
    const auto H = mesh.property_map<Face_index, double>("f:mean_curvature").first;
    const auto truth = mesh.property_map<Face_index, double>("f:truth");
    const auto mu = mesh.property_map<Face_index, double>("f:mu");
    const auto coherence = mesh.property_map<Face_index, double>("f:kernel_coherence");
    for (std::size_t i = f0; i < f1; ++i) {
      const Face_index f{Surface_mesh::size_type(i)};
      if (!std::isfinite(H[f])) throw Error("the " + estimator + " estimate is not finite at surfel " + std::to_string(i));
      v.lo = std::min(v.lo, H[f]), v.hi = std::max(v.hi, H[f]);
      if (truth.second) {
        const double error = std::abs(H[f] - truth.first[f]);
        v.linf = std::max(v.linf, error), v.error_sum += error, v.truth_sum += std::abs(truth.first[f]);
      }
      if (mu.second) v.massless += mu.first[f] == 0.0 ? 1 : 0;
      if (coherence.second) {
        v.incoherent += coherence.first[f] < least_kernel_coherence ? 1 : 0;
        v.least_coherence = std::min(v.least_coherence, coherence.first[f]);
      }
    }
    v.faces = f1 - f0;
    return v;
  }

  void add_values(nlohmann::json& summary, const Owned_values& v, bool has_truth) const {
    summary["min"] = v.lo;
    summary["max"] = v.hi;
    if (has_truth && v.faces > 0) {
      summary["linf"] = v.linf;
      const double mean = v.error_sum / double(v.faces), mean_abs_truth = v.truth_sum / double(v.faces);
      summary["mean_error"] = mean;
      summary["mean_abs_truth"] = mean_abs_truth;
      if (mean_abs_truth > 0) summary["relative_mean_error"] = mean / mean_abs_truth;
    }
  }

  void report_radii(nlohmann::json& summary, double h, double extent) const {
    if (summary.contains("ii_radius")) report_radius(summary, "the II radius R", summary["ii_radius"].get<double>(), h, extent);
    if (estimator == "lh") report_heat_kernel(summary, "lh", summary["t"].get<double>(), h);
    for (const char* key : {"radius", "r"})
      if (summary.contains(key)) report_radius(summary, "the " + estimator + " radius", summary[key].get<double>(), h, extent);
    if (summary.contains("least_radius"))  // local scales: the smallest surfel's ball
      report_radius(summary, "the smallest " + estimator + " radius (local scales)", summary["least_radius"].get<double>(), h, extent);
    if (estimator == "cnc" || estimator == "icnc") {
      const auto degenerate = summary["degenerate_balls"].get<std::size_t>(), small = summary["small_area_balls"].get<std::size_t>();
      if (degenerate > 0)
        add_warning(summary, std::to_string(degenerate) + " surfels: μ0 of the ball ≤ 0 (normals opposite to the faces): Ĥ = 0 there");
      if (small > 0)
        add_warning(summary, std::to_string(small) + " surfels: the ball holds too little surface (μ0 < 5 % of π R²) to trust Ĥ: Ĥ = 0 there");
    }
    if (estimator == "jet") {
      if (summary["widened"].get<std::size_t>() > 0)
        add_warning(summary, std::to_string(summary["widened"].get<std::size_t>()) +
                                 " surfels had too few centroids within the jet radius (twice the jet's 6 coefficients): their fit used the nearest ones");
      if (summary["failures"].get<std::size_t>() > 0)
        add_warning(summary, std::to_string(summary["failures"].get<std::size_t>()) +
                                 " surfels: the jet fit failed (Ĥ = 0 there)");
    }
  }

  void finish_timing(nlohmann::json& summary, const Progress& progress, double start) const {
    const double seconds = progress.seconds() - start;
    summary["seconds"] = seconds;
    progress.step("estimated the mean curvature (" + estimator + ") in " + std::to_string(seconds) + " s");
  }

  // The layers a slab reads beyond those it owns: the reach of every estimate of an owned
  // surfel (normals' radius, then the estimator's radius or L_h's reach) in voxels, + 2. At
  // local scales a normal reads the normals at L within the neighbourhood of its ρ first.
  int slab_halo(const Mean_curvature_parameters& p, double h) const {
    const double L = *p.length_scale;
    const double ii_radius = scaled_radius(p.radius_k.value_or(Scale_rule_defaults::ii_normal_radius_k), h, L);
    const double rho_neighbourhood = std::min(scaled_radius(Scale_rule_defaults::radius_k, h, L),
                                              Scale_rule_defaults::curvature_radius_neighbourhood_steps * h);
    const double normal_radius = normals != "ii"            ? 0.0
                                 : at_local_scales()   ? 2 * ii_radius + rho_neighbourhood
                                                       : ii_radius;
    double reach = normal_radius, t = 0;
    if (estimator == "lh") {
      Named_parameters np = parameters::length_scale(L);
      if (p.t) np = np.t(*p.t);
      if (p.c) np = np.t_coefficient(*p.c);
      if (p.alpha) np = np.alpha(*p.alpha);
      t = heat_kernel_time(h, np);
    } else if (estimator == "ii") {
      reach = std::max(reach, scaled_radius(p.radius_k.value_or(Scale_rule_defaults::ii_radius_k), h, L));
    } else {  // cnc, icnc: the ball, holding surfels with their normals
      reach += p.radius ? *p.radius : scaled_radius(Scale_rule_defaults::radius_k, h, L);
    }
    return std::max(3, brick_halo_voxels(reach, t, {h, h, h})[2]);
  }

  // Computes the surface in slabs of `source` when the plan asks for them (returns the exit
  // code); otherwise fills `plan` with why not and returns nothing (the whole surface at once).
  std::optional<int> run_if_slabs(const Loaded_input& in, const Slab_source& source, const Progress& progress,
                                  Slab_plan& plan) const {
    // Rank 0's answer on every rank: the ranks must take the same path (a broadcast follows).
    const bool fits = broadcast_from_rank_0(brick == "auto" &&
                                            whole_surface_surely_fits(source, slab_bytes_per_surfel(estimator, kernel_coherence)));
    if (fits) {
      plan.reason = "the whole surface fits the memory limit";
      return std::nullopt;
    }
    Layer_counts counts;
    if (processes().rank == 0) counts = count_layers(source, progress);
    if (processes().distributed()) counts = Layer_counts::from_text(broadcast_from_rank_0(counts.text()));
    if (counts.total_voxels() == 0) return std::nullopt;  // the whole input's reading says why
    const double h = source.geometry().h();
    const double L = chosen_length_scale(input, volume_to_area_length(counts.total_voxels(), counts.total_surfels(), h), h);
    const int halo = slab_halo(flags.resolve(h, L), h);
    bool coherence_off = false;  // auto: checked only when slabs with room for the check are fine
    try {
      plan = plan_slabs(source, counts, brick, halo, slab_bytes_per_surfel(estimator, kernel_coherence));
    } catch (const Resource_error& refused) {
      if (estimator != "lh" || kernel_coherence != "auto") throw;
      plan = plan_slabs(source, counts, brick, halo, slab_bytes_per_surfel(estimator, "off"));
      coherence_off = true;
    }
    // The check's memory costs thickness, and at the sizes that need slabs the cost model leaves
    // it off: auto computes thicker slabs without room for it, unless the first slab's estimate
    // for the whole surface turns it on (then the slabs with room for it are computed instead).
    Slab_plan with_room;
    bool tentative = false;
    if (estimator == "lh" && kernel_coherence == "auto" && !coherence_off && !plan.slabs.empty()) {
      Slab_plan thicker = plan_slabs(source, counts, brick, halo, slab_bytes_per_surfel(estimator, "off"));
      if (thicker.thickness > plan.thickness) with_room = std::exchange(plan, std::move(thicker)), tentative = true;
    }
    // Every rank computes the slabs rank 0 planned.
    auto agree = [&](Slab_plan& p) {
      if (const int thickness = broadcast_from_rank_0(p.thickness); thickness != p.thickness) {
        p.thickness = thickness;
        p.slabs = thickness > 0 ? make_slabs(source.lower(), source.dims(), thickness, p.halo) : std::vector<Brick>{};
      }
    };
    agree(plan);
    coherence_off = broadcast_from_rank_0(coherence_off) != 0;
    tentative = broadcast_from_rank_0(tentative) != 0;
    if (tentative) agree(with_room);
    if (plan.slabs.empty()) return std::nullopt;
    const int code = run_in_slabs(in, source, plan, coherence_off, tentative, progress);
    if (code != check_needs_room) return code;
    progress.step("the cost model checks the kernel's coherence for the whole surface: the slabs again, " +
                  std::to_string(with_room.thickness) + " voxel layers each, with room for the check");
    return run_in_slabs(in, source, with_room, false, false, progress);
  }

  // What run_in_slabs returns when its first slab, computed without the kernel-coherence check
  // (`tentative`), finds that the whole surface's cost model would check it.
  static constexpr int check_needs_room = -1;

  // `coherence_off`: --kernel-coherence auto, and slabs with room for the check were refused.
  // `tentative`: auto, slabs without room for the check (check_needs_room when it is wanted).
  int run_in_slabs(const Loaded_input& in, const Slab_source& source, const Slab_plan& plan, bool coherence_off,
                   bool tentative, const Progress& progress) const;

  // Why this run cannot be computed in slabs (empty: it can).
  std::string slab_refusal(const Binary_volume<>& volume) const {
    if (estimator == "jet") return "--estimator jet cannot be computed in slabs (its fit widens to the nearest centroids, beyond any halo)";
    if (estimator == "rloc") return "--estimator rloc cannot be computed in slabs (L_R-LOC runs on the dual triangulation of the whole surface)";
    if (!volume.is_isotropic()) return "slabs need cubic voxels (--resample makes them)";
    return {};
  }

  // A double in a slab's text: JSON has no infinity (a slab without surfels has lo = +inf), so
  // non-finite values travel as strings.
  static nlohmann::json exact(double x) {
    if (std::isfinite(x)) return x;
    return std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf";
  }
  static double exact(const nlohmann::json& j) {
    if (!j.is_string()) return j.get<double>();
    const std::string s = j.get<std::string>();
    return s == "inf" ? HUGE_VAL : s == "-inf" ? -HUGE_VAL : std::nan("");
  }
  // What a rank sends rank 0 with a slab's records: its sums and the layout of its records.
  static std::string slab_text(const Owned_values& v, const Normals_info& normals, const Ply_slab_layout& layout) {
    const nlohmann::json text = {{"lo", exact(v.lo)}, {"hi", exact(v.hi)}, {"linf", exact(v.linf)},
                                 {"error_sum", exact(v.error_sum)}, {"truth_sum", exact(v.truth_sum)}, {"faces", v.faces},
                                 {"massless", v.massless}, {"incoherent", v.incoherent},
                                 {"least_coherence", exact(v.least_coherence)},
                                 {"fallbacks", normals.fallbacks}, {"normals_repaired", normals.repaired},
                                 {"normals_oriented_by_trivial", normals.oriented_by_trivial},
                                 {"estimator_fallbacks", v.estimator_fallbacks},
                                 {"degenerate_balls", v.degenerate_balls}, {"small_area_balls", v.small_area_balls},
                                 {"local_lengths", v.local_lengths}, {"local_scale_passes", v.local_scale_passes},
                                 {"header", layout.header},
                                 {"vertex_record", layout.vertex_record}, {"face_record", layout.face_record},
                                 {"first_vertex", layout.first_vertex}, {"vertices", layout.vertices},
                                 {"first_face", layout.first_face}, {"slab_faces", layout.faces},
                                 {"slab_vertices", layout.slab_vertices}};
    return text.dump();
  }
  static Owned_values values_of(const nlohmann::json& t) {
    Owned_values v;
    v.lo = exact(t["lo"]), v.hi = exact(t["hi"]), v.linf = exact(t["linf"]), v.error_sum = exact(t["error_sum"]);
    v.truth_sum = exact(t["truth_sum"]), v.faces = t["faces"], v.massless = t["massless"], v.incoherent = t["incoherent"];
    v.least_coherence = exact(t["least_coherence"]);
    v.estimator_fallbacks = t["estimator_fallbacks"], v.degenerate_balls = t["degenerate_balls"];
    v.small_area_balls = t["small_area_balls"];
    for (const auto& [l, count] : t["local_lengths"].get<std::vector<std::pair<double, std::size_t>>>()) v.local_lengths[l] = count;
    v.local_scale_passes = t["local_scale_passes"];
    return v;
  }
  static Ply_slab_layout layout_of(const nlohmann::json& t) {
    Ply_slab_layout l;
    l.header = t["header"], l.vertex_record = t["vertex_record"], l.face_record = t["face_record"];
    l.first_vertex = t["first_vertex"], l.vertices = t["vertices"], l.first_face = t["first_face"];
    l.faces = t["slab_faces"], l.slab_vertices = t["slab_vertices"];
    return l;
  }
};

int Curvature_command::run_in_slabs(const Loaded_input& in, const Slab_source& source, const Slab_plan& plan,
                                    bool coherence_off, bool tentative, const Progress& progress) const {
  if (ascii) throw Input_error("--ascii: slabs (--brick) write binary PLY only");
  const Processes& ranks = processes();
  const bool writes = ranks.rank == 0;  // rank 0 gathers, writes and reports
  const double h = source.geometry().h();
  nlohmann::json summary = start_summary(in, h, plan.surfels);
  const double L = report_length_scale(summary, input, volume_to_area_length(plan.voxels, plan.surfels, h), h);
  const Mean_curvature_parameters parameters = flags.resolve(h, L);
  report_slab_plan(summary, plan);
  summary["processes"] = ranks.size;
  progress.step("computing " + std::to_string(plan.surfels) + " surfels in " + std::to_string(plan.slabs.size()) +
                " slabs of " + std::to_string(plan.thickness) + " voxel layers (halo " + std::to_string(plan.halo) +
                (ranks.distributed() ? ", on " + std::to_string(ranks.size) + " processes" : std::string()) +
                "): " + plan.reason);
  const Progress quiet(true);
  std::optional<Ply_slab_writer> writer;
  if (writes && !output.output.empty()) writer.emplace(output.output);
  std::optional<bool> coherence = coherence_off || tentative ? std::optional<bool>(false) : kernel_coherence_choice();
  bool wants_check = false;  // tentative: the first slab's estimate for the whole asks for the check
  if (coherence_off)
    add_warning(summary, "lh: the kernel's coherence was not checked: the thinner slabs that leave memory for it would "
                         "compute more than " + number_text(max_slab_work) + " times the surface; --kernel-coherence on "
                         "checks it anyway (with --brick N)");
  Owned_values values;
  Normals_info normals_info;
  std::size_t fallbacks = 0, repaired = 0, oriented = 0;
  const double start = progress.seconds();
  for (std::size_t i = 0; i < plan.slabs.size(); ++i) {
    const int owner = int(i % std::size_t(ranks.size));  // static, round robin
    if (owner == ranks.rank) {
      const Brick& slab = plan.slabs[i];
      Digital_surface surface(source.read(slab), surface_options(input));
      const auto [f0, f1] = slab_owned_faces(surface, slab);
      const std::size_t read = surface.number_of_surfels();
      Estimate e = estimate(surface, in, parameters, coherence, quiet);
      if (estimator == "lh" && (!coherence || (tentative && i == 0))) {
        // auto: the whole surface's choice, from this first slab's estimate scaled to the whole.
        const double whole = e.report["kernel_coherence_estimated_seconds"].get<double>() * double(plan.surfels) /
                             double(std::max<std::size_t>(1, read));
        wants_check = whole <= kernel_coherence_budget_seconds;
        coherence = wants_check && !tentative;
        if (*coherence != e.report["kernel_coherence_checked"].get<bool>()) {
          surface = Digital_surface(source.read(slab), surface_options(input));
          e = estimate(surface, in, parameters, coherence, quiet);
        }
        e.report["kernel_coherence_estimated_seconds"] = whole;
      }
      add_truth(surface, in);
      if (i == 0) {
        summary.update(e.report);
        normals_info = surface.normals_info();
      }
      Owned_values mine = owned_values(surface.mesh(), f0, f1);
      mine.count_report(e.report);
      if (surface.normals_info().local_scale_passes > 0) {
        const std::vector<double> ell = local_length_scales(surface, parameters::length_scale(*parameters.length_scale));
        for (std::size_t f = f0; f < f1; ++f) ++mine.local_lengths[ell[f]];
        mine.local_scale_passes = surface.normals_info().local_scale_passes;
      }
      const Normals_info slab_normals = surface.normals_info();
      std::optional<Ply_slab_part> part;
      if (!output.output.empty()) part.emplace(surface.mesh(), f0, f1, output_comment(in), output.output);
      surface = Digital_surface();
      release_free_memory();  // the next slab's checks see the memory this one freed as free
      if (writes) {
        values.add(mine);
        fallbacks += slab_normals.fallbacks, repaired += slab_normals.repaired, oriented += slab_normals.oriented_by_trivial;
        if (part) writer->append(*part);
      } else {
        const Ply_slab_layout layout = part ? part->layout() : Ply_slab_layout{};
        send_slab(slab_text(mine, slab_normals, layout), layout.owned_bytes(),
                  part ? part->owned_reader() : std::function<void(char*, std::size_t)>());
      }
      progress.step("slab " + std::to_string(i + 1) + "/" + std::to_string(plan.slabs.size()) + ": " +
                    std::to_string(f1 - f0) + " surfels (" + std::to_string(read) + " read)");
    } else if (writes) {
      const nlohmann::json text = nlohmann::json::parse(receive_slab_text(owner));
      values.add(values_of(text));
      fallbacks += text["fallbacks"].get<std::size_t>();
      repaired += text["normals_repaired"].get<std::size_t>();
      oriented += text["normals_oriented_by_trivial"].get<std::size_t>();
      if (writer) writer->append(layout_of(text), receive_slab_records(owner));
      progress.step("slab " + std::to_string(i + 1) + "/" + std::to_string(plan.slabs.size()) + " (rank " +
                    std::to_string(owner) + "): " + std::to_string(text["faces"].get<std::size_t>()) + " surfels");
    }
    // The first slab's choice of the kernel-coherence check holds for every slab, on every rank.
    if (i == 0 && tentative && broadcast_from_rank_0(wants_check) == 1) return check_needs_room;
    if (i == 0 && estimator == "lh" && kernel_coherence == "auto" && !coherence_off && !tentative)
      coherence = broadcast_from_rank_0(coherence.value_or(false) ? 1 : 0) == 1;
  }
  if (!writes) return 0;
  if (values.faces != plan.surfels)
    throw Error("slabs: " + std::to_string(values.faces) + " surfels computed, the volume has " + std::to_string(plan.surfels));
  for (const char* key : {"incoherent_kernel_surfels", "min_kernel_coherence"}) summary.erase(key);
  if (summary.value("kernel_coherence_checked", false)) {
    summary["incoherent_kernel_surfels"] = values.incoherent;
    summary["min_kernel_coherence"] = values.least_coherence;
  }
  if (summary.contains("fallbacks")) summary["fallbacks"] = values.estimator_fallbacks;
  if (estimator == "cnc" || estimator == "icnc")
    summary["degenerate_balls"] = values.degenerate_balls, summary["small_area_balls"] = values.small_area_balls;
  if (estimator == "lh") report_kernel_coherence(summary, plan.surfels, coherence_off ? "off" : kernel_coherence);
  normals_info.fallbacks = fallbacks, normals_info.repaired = repaired, normals_info.oriented_by_trivial = oriented;
  normals_info.massless = values.massless;
  report_normal_counts(summary, normals_info, plan.surfels);
  normals_info.local_scale_passes = values.local_scale_passes;
  set_local_length_distribution(normals_info, values.local_lengths, L, h);
  report_local_lengths(summary, normals_info, h, plan.surfels);
  summary["fallback_counts_counted_in"] =
      "the slabs' read boxes (normal_fallbacks, normal_repairs, fallbacks, degenerate_balls, small_area_balls: a halo "
      "surfel is counted by each slab reading it)";
  report_radii(summary, h, plan.extent);
  summary["slab_voxels"] = source.reading();
  finish_timing(summary, progress, start);
  add_values(summary, values, in.shape != nullptr);
  if (writer) {
    writer->commit();
    summary["output"] = output.output;
    progress.step("wrote " + output.output);
  }
  print_summary(summary, output);
  return 0;
}

}  // namespace

Command add_curvature_command(CLI::App& app) {
  auto command = std::make_shared<Curvature_command>();
  CLI::App* sub = app.add_subcommand("curvature", "Estimate the mean curvature H of ∂_h M (METHOD §7)");
  add_input_options(*sub, command->input);
  add_output_options(*sub, command->output,
                     "write the surface (.ply: face properties mean_curvature [ii_mean_curvature normal_repair "
                     "normal_radius kernel_coherence truth error])");
  sub->add_flag("--ascii", command->ascii, "write ASCII PLY instead of binary")->group("Output");
  add_brick_option(*sub, command->brick);
  sub->add_option("--estimator", command->estimator, "the estimator:" + registry_help(mean_curvature_estimator_names(), mean_curvature_estimator_description))
      ->check(CLI::IsMember(mean_curvature_estimator_names()))->capture_default_str()->group("Estimator");
  sub->add_option("--normals", command->normals, "normals that orient the estimate (and give μ for lh): ii, true, trivial")
      ->check(CLI::IsMember({"ii", "true", "trivial"}))->capture_default_str()->group("Estimator");
  add_normal_repair_option(*sub, command->normal_repair, "Estimator");
  add_curvature_options(*sub, command->flags);
  sub->add_option("--kernel-coherence", command->kernel_coherence,
                  "lh: measure where the kernel mixes facing sheets or outgrows the curvature radius (normal coherence "
                  "< 1/2, counted and written as the face property kernel_coherence): auto (when the cost model "
                  "expects it to add at most " + std::to_string(int(kernel_coherence_budget_seconds)) + " s), on or off")
      ->check(CLI::IsMember({"auto", "on", "off"}))->capture_default_str()->group("Estimator");
  sub->add_option("--sheet-kernel", command->sheet_kernel,
                  "lh: where the kernel's coherence is below " + number_text(sheet_kernel_coherence) +
                  ", sum it over the surfel's own sheet only (the surfels reached along the surface within the "
                  "kernel's reach), leaving out the facing sheet of a thin part or gap: on, or off (the article's L_h)")
      ->check(CLI::IsMember({"on", "off"}))->capture_default_str()->group("Estimator");
  return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

}  // namespace dlap::cli
