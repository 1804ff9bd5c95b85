#pragma once
// `--axes` of fdt and sweep: the axes of the perturbing force and of B and chi
// (fdt_parameters::axes).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "edwards/protocols/fdt.hpp"

namespace edwards::cli {

inline void add_axes_option(CLI::App* sub, std::vector<int>& axes) {
  sub->add_option_function<std::string>(
         "--axes",
         [&axes](const std::string& v) { axes = axes_from_name(v); },
         "axes of the force and of B, chi: x (the paper's, vorticity), z (the gradient direction) or xz (both in the "
         "same branches, each with its own signs: the headline T_dyn fits the mean of the two, each axis alone and "
         "T_z / T_x beside it)")
      ->check(CLI::IsMember({"x", "z", "xz"}))
      ->default_str("x");
}

}  // namespace edwards::cli
