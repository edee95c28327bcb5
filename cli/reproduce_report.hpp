// The report of `nvs reproduce`: summary.json (also what --json prints), report.md (the table) and
// index.html (one page that stands alone: the table on top, then each row with its figures embedded,
// their captions, the command that made them and its run time, and links to each figure's SVG and
// the CSV of what it plots, beside it in the report folder).
#pragma once

#include "cli/reproduce_rows.hpp"
#include "cli/reproduce_run.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace nvs::cli::reproduce {

// The band as text: "[lo, hi]", ">= lo" or "<= hi".
std::string band_text(const Band& band);

// nvs's number as shown, to the row's significant digits; "-" when there is none.
std::string value_text(const Row& row, const RowResult& result);

// rows (id, what, thesis, band, nvs, status, command, seconds, ...), passed, short, needs_run.
nlohmann::json summary_json(const std::vector<Row>& rows, const std::vector<RowResult>& results,
                            const std::string& invocation, double wall_time_s);

// Writes summary.json, report.md and index.html into `out`.
void write_report(const std::filesystem::path& out, const std::vector<Row>& rows,
                  const std::vector<RowResult>& results, const nlohmann::json& summary);

}  // namespace nvs::cli::reproduce
