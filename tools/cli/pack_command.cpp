// `thermodem pack`: build a sample and write it to a reusable sample file.
#include "cli/commands.hpp"
#include "driver/run.hpp"
#include "thermodem/analysis/fabric.hpp"
#include "thermodem/checkpoints/sample_file.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <iostream>
#include <map>
#include <string>

namespace thermodem {
namespace {

nlohmann::json stats_json(const dem::PackingSpec& spec, const dem::SampleStats& s, const dem::SampleFabric& f) {
  nlohmann::json j = {{"boundary", dem::packing_boundary_name(spec.boundary)},
          {"elements", s.elements},
          {"bonds", s.bonds},
          {"coordination", s.coordination},
          {"solid_fraction", s.solid_fraction},
          {"mean_radius_m", s.mean_radius_m},
          {"delaunay_edges", s.delaunay_edges},
          {"dropped_edges", s.dropped_edges},
          {"max_overlap_ratio", s.max_overlap_ratio},
          {"packing_s", s.packing_seconds}};
  j.update(fabric_json(f));
  return j;
}

}  // namespace

void add_pack_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("pack", "pack and bond a cubic sample, write it as a sample file (HDF5)");
  auto spec = std::make_shared<dem::PackingSpec>();
  auto out = std::make_shared<std::string>();
  auto json_out = std::make_shared<bool>(false);
  cmd->add_option("--elements", spec->elements, "element count")->capture_default_str()->check(CLI::Range(8, 100000000));
  cmd->add_option("--side", spec->box_side_m, "cube side [m]")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--radius-range", spec->radius_range, "relative range of the uniform radius distribution")
      ->capture_default_str()->check(CLI::Range(0.0, 0.99));
  cmd->add_option("--solid-fraction", spec->solid_fraction, "target solid fraction")
      ->capture_default_str()->check(CLI::Range(0.05, 0.72));
  cmd->add_option("--seed", spec->seed, "random seed")->capture_default_str();
  cmd->add_option("--boundary", spec->boundary,
                  "walls: six rigid walls (paper 4.3); periodic: a periodic cube cut along its faces")
      ->transform(CLI::CheckedTransformer(std::map<std::string, dem::PackingBoundary>{
                                              {"walls", dem::PackingBoundary::walls},
                                              {"periodic", dem::PackingBoundary::periodic}},
                                          CLI::ignore_case))
      ->default_str("periodic");
  cmd->add_option("--out", *out, "sample file to write (.h5)")->required();
  cmd->add_flag("--json", *json_out, "print the statistics as JSON");
  cmd->callback([&exit_code, spec, out, json_out] {
    exit_code = guarded([&] {
      // The folder of --out is made first (as `export` makes its file's), so that a path that
      // cannot be written fails before the packing, not after it.
      const std::filesystem::path file(*out);
      std::error_code ec;
      if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
      if (ec)
        throw std::invalid_argument("--out " + *out + ": cannot create its folder " + file.parent_path().string() +
                                    " (" + ec.message() + ")");
      dem::Scenario sc;
      sc.sample.build = *spec;
      dem::SampleStats stats;
      const dem::SampleGeometry g = obtain_sample(sc, stats);
      dem::write_sample(g, *out);
      const dem::SampleFabric fabric = dem::sample_fabric(g);
      if (*json_out) {
        std::cout << stats_json(*spec, stats, fabric).dump(2) << "\n";
      } else {
        std::printf("%s: %zu elements, %zu bonds (%zu Delaunay edges, %zu dropped), coordination %.3f,\n"
                    "  solid fraction %.4f, fabric eigenvalues %.4f %.4f %.4f, max overlap %.3g r_mean, packed in %.2f s\n",
                    out->c_str(), stats.elements, stats.bonds, stats.delaunay_edges, stats.dropped_edges,
                    stats.coordination, stats.solid_fraction, stats.fabric_eigenvalues[0],
                    stats.fabric_eigenvalues[1], stats.fabric_eigenvalues[2], stats.max_overlap_ratio,
                    stats.packing_seconds);
        std::printf("  fabric spread %.2e, |F - I/3| %.2e; interior (%zu elements > %.1f um from the faces, "
                    "coordination %.3f, solid fraction %.4f; %zu bonds): eigenvalues %.4f %.4f %.4f, spread %.2e, |F - I/3| %.2e\n",
                    fabric.all.eigenvalue_spread, fabric.all.deviatoric_norm, fabric.interior_elements,
                    fabric.margin_m * 1e6, fabric.interior_coordination, fabric.interior_solid_fraction,
                    fabric.interior.bonds,
                    fabric.interior.eigenvalues[0], fabric.interior.eigenvalues[1], fabric.interior.eigenvalues[2],
                    fabric.interior.eigenvalue_spread, fabric.interior.deviatoric_norm);
      }
    });
  });
}

}  // namespace thermodem
