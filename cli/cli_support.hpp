// What every `nvs` verb shares: how results are reported (one JSON object on stdout with --json,
// human-readable text on stderr) and how option values are checked (InputError naming the option).
#pragma once

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/validation.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace nvs::cli {

// Prints the verb's result: the JSON object on stdout when json is set; `text` goes to stderr.
inline void report(bool json, const nlohmann::json& result, const std::string& text) {
  if (json) std::printf("%s\n", result.dump().c_str());
  if (!text.empty()) std::fprintf(stderr, "%s", text.c_str());
}

inline void require_positive(double value, const std::string& option) { require_positive_finite(value, option); }

inline void require_non_negative(double value, const std::string& option) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError(option + " = " + format_double(value) + ": must be non-negative and finite");
  }
}

}  // namespace nvs::cli
