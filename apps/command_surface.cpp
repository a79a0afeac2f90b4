// dlap surface: digitize a shape or read an image/mesh, build the digital surface and
// write it (OFF/PLY) with a summary.
#include <CGAL/Polygon_mesh_processing/connected_components.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <variant>

#include "commands.h"
#include "dlap/surface/digital_surface.h"
#include "dlap/surface/dual_triangulation.h"
#include "dlap/support/errors.h"
#include "dlap/io/mesh_output.h"
#include "inputs.h"
#include "reports.h"

namespace dlap::cli {

void add_output_options(CLI::App& command, Output_options& o, const std::string& output_help) {
  command.add_option("-o,--output", o.output, output_help)->group("Output");
  command.add_flag("--json", o.json, "print one JSON object on stdout instead of text")->group("Output");
  command.add_flag("-q,--quiet", o.quiet, "no progress lines on stderr")->group("Output");
}

void print_summary(const nlohmann::json& result, const Output_options& options) {
  nlohmann::json summary = result;
  if (!summary.contains("warnings")) summary["warnings"] = nlohmann::json::array();  // every summary has the list
  print_warnings(summary);
  if (options.json) {
    std::cout << summary.dump() << std::endl;
    return;
  }
  for (auto it = summary.begin(); it != summary.end(); ++it) std::cout << it.key() << "  " << it.value() << "\n";
}

void add_report(nlohmann::json& summary, const Report& report) {
  for (const auto& [key, value] : report.entries())
    std::visit([&summary, &key = key](const auto& v) { summary[key] = v; }, value);
}

std::string registry_help(const std::vector<std::string>& names, std::string (*describe)(const std::string&)) {
  std::string text;
  for (const std::string& name : names) text += "\n  " + name + ": " + describe(name);
  return text;
}

namespace {

struct Surface_command {
  Input_options input;
  Output_options output;
  std::string dual, dual_projected;
  bool ascii = false;

  int run() const {
    const Progress progress(output.quiet);
    Loaded_input in = load_input(input, progress);
    if (!dual_projected.empty() && !in.projection())
      throw Input_error("--dual-projected needs a known surface (implicit shape, formula or mesh input)");
    Digital_surface surface(std::move(in.volume), surface_options(input));
    Surface_mesh& mesh = surface.mesh();  // carries the output face properties
    std::vector<std::size_t> component_of(mesh.number_of_faces());
    const std::size_t components =
        CGAL::Polygon_mesh_processing::connected_components(mesh, CGAL::make_property_map(component_of));
    const double seconds = progress.seconds();
    progress.step("built the digital surface: " + std::to_string(mesh.number_of_faces()) + " surfels");

    const double h = surface.sampling_step();
    nlohmann::json summary = {
        {"input", in.description},
        {"h", h},
        {"voxels", surface.volume().size()},
        {"inside_voxels", surface.volume().count()},
        {"surfels", mesh.number_of_faces()},
        {"vertices", mesh.number_of_vertices()},
        {"edges", mesh.number_of_edges()},
        {"euler_characteristic", euler_characteristic(mesh)},
        {"components", components},
        {"trivial_area", surface.digital_area()},
        {"seconds", seconds},
    };
    report_input_geometry(summary, in);

    Output_batch outputs;  // appear together at the end, or none of them
    if (!output.output.empty()) {
      // Face properties as plain numbers so that PLY readers see them.
      const auto cells = surface.surfel_map();
      auto axis = mesh.add_property_map<Face_index, std::int8_t>("f:axis").first;
      auto sign = mesh.add_property_map<Face_index, std::int8_t>("f:sign").first;
      auto component = mesh.add_property_map<Face_index, std::int32_t>("f:component").first;
      for (auto f : mesh.faces()) {
        axis[f] = std::int8_t(cells[f].axis);
        sign[f] = std::int8_t(cells[f].sign);
        component[f] = std::int32_t(component_of[std::size_t(f)]);
      }
      outputs.write_mesh(output.output, mesh, ascii, "dlap surface: " + in.description);
      summary["output"] = output.output;
    }
    if (!dual.empty()) {
      outputs.write_mesh(dual, make_dual_triangulation(surface), ascii, "dlap: dual triangulation of " + in.description);
      summary["dual"] = dual;
    }
    if (!dual_projected.empty()) {
      const auto xi = in.projection();
      const Surface_mesh gamma_p = make_projected_dual_triangulation(surface, [&](const Point_3& p) {
        const Eigen::Vector3d q = xi(Eigen::Vector3d(p.x(), p.y(), p.z()));
        return Point_3(q.x(), q.y(), q.z());
      });
      outputs.write_mesh(dual_projected, gamma_p, ascii, "dlap: projected dual triangulation of " + in.description);
      summary["dual_projected"] = dual_projected;
    }
    outputs.commit();
    for (const char* key : {"output", "dual", "dual_projected"})
      if (summary.contains(key)) progress.step("wrote " + summary[key].get<std::string>());

    if (!summary.contains("warnings")) summary["warnings"] = nlohmann::json::array();
    if (components > 1)
      add_warning(summary, std::to_string(components) + " connected components: several objects, or a step h too coarse for a thin part");
    print_warnings(summary);
    if (output.json) {
      std::cout << summary.dump() << std::endl;
    } else {
      std::cout << "input                 " << in.description << "\n"
                << "h                     " << h << (in.length_unit.empty() ? "" : " " + in.length_unit) << "\n"
                << "voxels (box/inside)   " << surface.volume().size() << " / " << summary["inside_voxels"] << "\n"
                << "surfels               " << mesh.number_of_faces() << "\n"
                << "vertices              " << mesh.number_of_vertices() << "\n"
                << "edges                 " << mesh.number_of_edges() << "\n"
                << "euler characteristic  " << summary["euler_characteristic"] << "\n"
                << "components            " << components << "\n"
                << "trivial area          " << summary["trivial_area"] << "\n"
                << "seconds               " << seconds << "\n";
    }
    return 0;
  }
};

}  // namespace

Command add_surface_command(CLI::App& app) {
  auto command = std::make_shared<Surface_command>();
  CLI::App* sub = app.add_subcommand(
      "surface", "Digitize a shape (or read an image or a closed mesh) and build its digital surface ∂_h M");
  add_input_options(*sub, command->input);
  add_output_options(*sub, command->output, "write the quad mesh (.off or .ply with face properties axis, sign, component)");
  sub->add_option("--dual", command->dual, "also write the dual triangulation Γ (.off or .ply)")->group("Output");
  sub->add_option("--dual-projected", command->dual_projected,
                  "also write Γ^P, Γ with its vertices projected on the true surface")->group("Output");
  sub->add_flag("--ascii", command->ascii, "write ASCII PLY instead of binary")->group("Output");
  return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

}  // namespace dlap::cli
