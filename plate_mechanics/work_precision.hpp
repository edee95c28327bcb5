// Work-precision study of the static deflection series (deflection.hpp): for a plate, a stressed
// plate and a membrane, each at the centre and at an off-centre point, the series is evaluated at
// tolerances 1e-2 ... 1e-14, each evaluation repeated until 0.02 s have passed so that its time is
// measurable; the true error is measured against an evaluation at 1e-15, whose own error bound is
// reported beside it.
#pragma once

#include <string>
#include <vector>

namespace nvs::plate {

struct DeflectionPrecisionRow {
  std::string case_name;               // plate-centre, plate-offcentre, stressed-plate-centre, membrane-...
  double tol = 0.0;                    // the series' relative tolerance
  double w = 0.0;                      // deflection at that tolerance (m)
  double error_estimate = 0.0;         // the series' own bound on |w - exact|
  double true_error = 0.0;             // |w - w at 1e-15|
  double reference_error_bound = 0.0;  // the bound of the 1e-15 evaluation
  long long terms = 0;
  double time_per_evaluation_s = 0.0;
};

std::vector<DeflectionPrecisionRow> deflection_work_precision();

}  // namespace nvs::plate
