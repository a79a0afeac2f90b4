// The honest part of every command's summary: a "warnings" list and counts for each fallback
// or degenerate choice (II fallbacks, massless surfels, kernels narrower than the grid,
// neighbourhoods below two voxels or beyond the object). Each warning is also printed on
// stderr, with or without --quiet.
#ifndef DLAP_APPS_REPORTS_H
#define DLAP_APPS_REPORTS_H

#include <nlohmann/json.hpp>
#include <string>

#include "dlap/surface/digital_surface.h"
#include "inputs.h"

namespace dlap::cli {

/// Prints each entry of summary["warnings"] on stderr as "dlap: warning: ...".
void print_warnings(const nlohmann::json& summary);

/// The L of --length-scale (chosen_length_scale), recorded as "length_scale" (a length) and
/// "length_scale_rule" (auto, article or given). Returns L.
double report_length_scale(nlohmann::json& summary, const Input_options& options, const Digital_surface& surface);
/// report_length_scale with the measured 3V/A given (at grid step h).
double report_length_scale(nlohmann::json& summary, const Input_options& options, double measured, double h);

/// "alpha" and "c" of t = c L^(2-alpha) h^alpha (given or default), unless --t was given.
void report_heat_kernel_rule(nlohmann::json& summary, const Heat_kernel_flags& flags);

/// Appends `message` to summary["warnings"].
void add_warning(nlohmann::json& summary, const std::string& message);

/// "normal_fallbacks", "massless_surfels" and, for II normals, "normal_repairs" (the surfels
/// whose normal came from a smaller ball, was turned towards n_s, or is n_s) of the surface's
/// normals, each warned when not 0.
void report_normals(nlohmann::json& summary, const Digital_surface& surface);
/// report_normals with the counts of `info` (a surface computed in slabs: the slabs' sums).
void report_normal_counts(nlohmann::json& summary, const Normals_info& info, std::size_t surfels);
/// The distribution of the local lengths ℓ of `info` (local_length_scales, in lengths and voxels
/// of side h) and the warning for surfels held at the smallest ℓ, of n surfels; nothing without
/// local scales.
void report_local_lengths(nlohmann::json& summary, const Normals_info& info, double h, std::size_t surfels);

/// The II normals' repairs of `surface` (Digital_surface::normal_repairs()) as the face
/// properties f:normal_repair (0 none, 1 a smaller ball, 2 turned towards n_s, 3 n_s)
/// and f:normal_radius (the radius of the ball each normal came from, a length; 0 for n_s).
/// Nothing when the normals are not II normals.
void add_normal_repair_properties(Digital_surface& surface);

/// lh's kernel coherence (the estimator's report in `summary`): warns about the surfels whose
/// kernel mixes facing sheets, or that the check was skipped (`asked` "auto" above the limit).
void report_kernel_coherence(nlohmann::json& summary, std::size_t surfels, const std::string& asked);

/// Warns when the heat kernel of time t (length²) has σ = √(2t) below 1.5 grid steps: the
/// operator then sees the staircase more than the surface.
void report_heat_kernel(nlohmann::json& summary, const std::string& what, double t, double h);

/// Warns when a neighbourhood radius (a length) is below 2 grid steps, or above half the
/// object's largest extent (the ball then holds the whole object).
void report_radius(nlohmann::json& summary, const std::string& what, double radius, const Digital_surface& surface);
/// The largest side of the box of the surface's vertices.
double largest_extent(const Digital_surface& surface);
/// report_radius at grid step h for an object of largest extent `extent`.
void report_radius(nlohmann::json& summary, const std::string& what, double radius, double h, double extent);

}  // namespace dlap::cli

#endif
