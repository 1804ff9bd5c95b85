// `edwards pool`: independent fdt runs (other packings, seeds, machines) analysed as one.
#include <fmt/core.h>

#include "edwards/core/units.hpp"
#include "edwards/protocols/fdt.hpp"
#include "figures.hpp"
#include "registry.hpp"

namespace {

struct pool_options_cli {
  edwards::fdt_pool_parameters p;
  bool figures = true;
  std::string units = "reduced";
};

const edwards::cli::registrar pool{{"pool", 32, [](CLI::App& app) -> std::function<int()> {
  auto opt = std::make_shared<pool_options_cli>();
  auto* sub = app.add_subcommand(
      "pool", "pool independent fdt runs (output files of one protocol) into one T_dyn analysis per force, each force "
              "over the runs that ran it (their force sets may differ), the jackknife over those runs when there are 4 "
              "or more (else over their trajectories), with each run alone as the error test");
  sub->add_option("inputs", opt->p.inputs,
                  "fdt output files (HDF5), complete runs of one protocol; the pool's forces are the union of theirs, in "
                  "order of first appearance (forces within 1e-3 relative are one)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opt->p.output,
                  "output HDF5 file with the pooled analysis (the /results of an fdt output); <output>.summary.json beside it")
      ->capture_default_str();
  sub->add_option("--t-min", opt->p.t_min,
                  "refit every input with the fit window from this lag time (0: the inputs' own window)")
      ->capture_default_str();
  sub->add_option("--units", opt->units, "units of --t-min: reduced (R_u = R1) or paper (R_u = R1 + R2, docs/units.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"reduced", "paper"}));
  sub->add_flag("!--no-figures", opt->figures, "do not draw the PNG figures");
  return [opt] {
    opt->p.t_min = edwards::unit_system::convert(opt->p.t_min, "time", edwards::unit_system::named(opt->units),
                                                 edwards::unit_system{});
    auto meta = edwards::io::run_metadata::from_command_line(edwards::cli::command_line().argc,
                                                            edwards::cli::command_line().argv, "pool");
    const auto summary = edwards::pool_fdt(opt->p, meta);
    fmt::print("{}", edwards::format_summary(summary));
    for (const auto& pf : summary.per_force) fmt::print("\n{}", pf.fdt.summary_table());
    fmt::print("  output          {}\n", opt->p.output);
    if (opt->figures) edwards::cli::draw_figures("fdt", opt->p.output);
    return 0;
  };
}}};

}  // namespace
