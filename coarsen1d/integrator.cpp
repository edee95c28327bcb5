#include "integrator.hpp"

#include "common/error.hpp"

namespace nvs::coarsen1d {

std::unique_ptr<Integrator> make_cvode_integrator(bool bdf, double rtol);
std::unique_ptr<Integrator> make_arkode_integrator(double rtol);
std::unique_ptr<Integrator> make_gsl_integrator(double rtol);
std::unique_ptr<Integrator> make_dopri5_integrator(double rtol);

std::string to_string(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::cvode_bdf: return "cvode-bdf";
    case IntegratorKind::cvode_adams: return "cvode-adams";
    case IntegratorKind::arkode_erk: return "arkode-erk";
    case IntegratorKind::gsl_rk8pd: return "gsl-rk8pd";
    case IntegratorKind::dopri5: return "nvs-dopri5";
  }
  return "unknown";
}

std::vector<IntegratorKind> all_integrators() {
  return {IntegratorKind::cvode_bdf, IntegratorKind::cvode_adams, IntegratorKind::arkode_erk, IntegratorKind::gsl_rk8pd,
          IntegratorKind::dopri5};
}

IntegratorKind parse_integrator(const std::string& text, const std::string& source) {
  for (auto kind : all_integrators()) {
    if (text == to_string(kind)) return kind;
  }
  throw InputError(source + ": unknown integrator '" + text +
                   "' (expected cvode-bdf, cvode-adams, arkode-erk, gsl-rk8pd or nvs-dopri5)");
}

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, double rtol) {
  switch (kind) {
    case IntegratorKind::cvode_bdf: return make_cvode_integrator(true, rtol);
    case IntegratorKind::cvode_adams: return make_cvode_integrator(false, rtol);
    case IntegratorKind::arkode_erk: return make_arkode_integrator(rtol);
    case IntegratorKind::gsl_rk8pd: return make_gsl_integrator(rtol);
    case IntegratorKind::dopri5: return make_dopri5_integrator(rtol);
  }
  throw InputError("unknown integrator");
}

}  // namespace nvs::coarsen1d
