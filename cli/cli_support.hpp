// What every `nvs` verb shares: how results are reported (one JSON object on stdout with --json,
// human-readable text on stderr) and how option values are checked (InputError naming the option).
#pragma once

#include "common/error.hpp"
#include "common/number_format.hpp"
#include "common/validation.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <utility>
#include <cstdio>
#include <string>

namespace nvs::cli {

// Thrown by a verb that has written all its output and must still end with another exit status
// (`nvs reproduce` when a row fell short: 1); main returns `status`.
struct ExitStatus {
  int status;
};

// Prints the verb's result: the JSON object on stdout when json is set; `text` goes to stderr.
inline void report(bool json, const nlohmann::json& result, const std::string& text) {
  if (json) std::printf("%s\n", result.dump().c_str());
  if (!text.empty()) std::fprintf(stderr, "%s", text.c_str());
}

inline void require_positive(double value, const std::string& option) { require_positive_finite(value, option); }

// `ensemble --resume DIR` reads its experiment from DIR: only how to run it (--threads, --json) may
// be given with it.
inline void require_only_run_options(const CLI::App& verb, const std::string& resume_dir) {
  for (const CLI::Option* option : verb.get_options()) {
    const std::string name = option->get_name();
    if (option->count() > 0 && name != "--resume" && name != "--threads" && name != "--json" && name != "--help") {
      throw InputError(name + ": not with --resume (the experiment is read from " + resume_dir + "/partial/journal.json)");
    }
  }
}

inline void require_non_negative(double value, const std::string& option) {
  if (!std::isfinite(value) || value < 0.0) {
    throw InputError(option + " = " + format_double(value) + ": must be non-negative and finite");
  }
}

// "I/K" or "NMIN:NMAX": two integers around the separator; InputError naming the option otherwise.
inline std::pair<int, int> parse_integer_pair(const std::string& text, char separator, const std::string& option) {
  const auto at = text.find(separator);
  int a = 0, b = 0;
  const bool ok = at != std::string::npos &&
                  std::from_chars(text.data(), text.data() + at, a).ptr == text.data() + at &&
                  std::from_chars(text.data() + at + 1, text.data() + text.size(), b).ptr == text.data() + text.size() &&
                  at > 0 && at + 1 < text.size();
  if (!ok) throw InputError(option + " '" + text + "': expected two integers separated by '" + separator + "'");
  return {a, b};
}

// --shard I/K, checked: 0 <= I < K.
inline std::pair<int, int> parse_shard(const std::string& text) {
  const auto [index, count] = parse_integer_pair(text, '/', "--shard");
  if (count < 1 || index < 0 || index >= count) throw InputError("--shard '" + text + "': need 0 <= I < K");
  return {index, count};
}

}  // namespace nvs::cli
