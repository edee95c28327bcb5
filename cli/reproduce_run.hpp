// Running one row of `nvs reproduce`: its commands as subprocesses of this same binary
// (/proc/self/exe), each with its stdout and stderr kept in the row's folder, the row's number read
// from that output, held against the row's band, and its figures (SVG and the CSV they plot) copied
// into the row's folder so that the report stands alone.
#pragma once

#include "cli/reproduce_rows.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace nvs::cli::reproduce {

// Where a run writes, and how its paths are shown: the commands run with absolute paths, and the
// report shows them as the user would type them (e.g. report/fig4.8, data/scenes).
struct RunPlaces {
  std::filesystem::path out;        // the report folder
  std::string out_shown;            // ... as given on the command line
  std::optional<std::filesystem::path> from;  // --from, when given
  std::string from_shown;           // ... as given, or "runs" when not
  std::filesystem::path scenes;     // the shipped scenes (data/scenes)
};

struct FigureFiles {
  std::string svg, csv;  // relative to the report folder
  std::string caption;
};

struct RowResult {
  std::string status;              // pass, short or needs-run
  std::optional<double> value;     // nvs's number (none for needs-run, or when the command failed)
  std::string problem;             // why there is no number, when the row ran without one
  double seconds = 0;              // wall time of the row's commands
  std::string command;             // the command line(s) that reproduce this row alone, as shown
  std::vector<FigureFiles> figures;  // the figures that were drawn
};

// The row's command lines as shown in the report ("nvs ..."; several joined by " && ").
std::string shown_command(const Row& row, const RunPlaces& places);

// Runs the row (or, for a row from a run folder, reads that folder when --from has it).
RowResult run_row(const Row& row, const RunPlaces& places);

// Whether value lies in the band.
bool within(const Band& band, double value);

}  // namespace nvs::cli::reproduce
