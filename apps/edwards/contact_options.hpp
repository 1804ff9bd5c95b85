#pragma once
#include <CLI/CLI.hpp>

#include "edwards/contact/contact_parameters.hpp"

namespace edwards::cli {

// The contact-law options shared by every subcommand that runs dynamics.
inline void add_contact_options(CLI::App* sub, contact_parameters& c) {
  sub->add_option("--friction,--mu", c.friction, "Coulomb friction mu (0: frictionless Hertz)")->capture_default_str();
  sub->add_option("--damping", c.damping, "viscous damping model: none, constant, viscoelastic, restitution")
      ->capture_default_str();
  sub->add_option("--eta-n", c.eta_n, "viscoelastic: gamma_n = eta_n a m_eff")->capture_default_str();
  sub->add_option("--tangential-ratio", c.tangential_ratio, "viscoelastic: gamma_t / gamma_n")->capture_default_str();
  sub->add_option("--gamma-n", c.gamma_n, "constant: normal damping coefficient")->capture_default_str();
  sub->add_option("--gamma-t", c.gamma_t, "constant: tangential damping coefficient")->capture_default_str();
  sub->add_option("--restitution", c.restitution, "restitution: coefficient of restitution e")->capture_default_str();
  sub->add_option("--poisson-ratio", c.poisson_ratio, "Poisson ratio nu of the grains")->capture_default_str();
}

}  // namespace edwards::cli
