// `nvs reproduce`: the thesis's results as one report (issue 27, docs/reproduce.md). Each row of the
// rows table (data/reproduce_rows.toml, or --rows FILE) runs an nvs verb with --json as a subprocess
// of this binary, reads its number and holds it against the row's band; rows from long engine runs
// read finished run folders under --from, and are "needs-run" without one. Writes OUT/index.html,
// OUT/report.md and OUT/summary.json (--json prints the summary), a progress line per row on
// stderr; exit 0 when every row that ran passed, 1 when any fell short, 2 on bad input.
#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "cli/reproduce_report.hpp"
#include "cli/reproduce_rows.hpp"
#include "cli/reproduce_run.hpp"
#include "common/atomic_file.hpp"
#include "common/elapsed.hpp"

#include <cstdio>
#include <memory>
#include <sstream>

namespace nvs::cli {

namespace {

using namespace nvs::cli::reproduce;

struct ReproduceArgs {
  std::string out;
  std::string only;
  std::string from;
  std::string rows = NVS_REPRODUCE_ROWS;
  bool list = false;
  bool json = false;
};

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> tokens;
  std::stringstream stream(text);
  for (std::string token; std::getline(stream, token, ',');) {
    if (!token.empty()) tokens.push_back(token);
  }
  return tokens;
}

// The rows --only names, in table order; InputError naming an id that matches no row.
std::vector<Row> selected_rows(const std::vector<Row>& rows, const std::string& only) {
  if (only.empty()) return rows;
  const auto tokens = split_commas(only);
  if (tokens.empty()) throw InputError("--only '" + only + "': no row ids");
  for (const auto& token : tokens) {
    bool found = false;
    for (const auto& row : rows) found = found || row_selected(row, token);
    if (!found) {
      std::string ids;
      for (const auto& row : rows) ids += (ids.empty() ? "" : ", ") + row.id;
      throw InputError("--only '" + token + "': no such row; the rows are " + ids +
                       " (a figure or section number alone, e.g. 4.8 or 6.4, selects its rows)");
    }
  }
  std::vector<Row> chosen;
  for (const auto& row : rows) {
    for (const auto& token : tokens) {
      if (row_selected(row, token)) {
        chosen.push_back(row);
        break;
      }
    }
  }
  return chosen;
}

void print_list(const std::vector<Row>& rows, bool json) {
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& row : rows) {
      list.push_back({{"id", row.id}, {"what", row.what}, {"seconds", row.seconds}, {"needs", row.needs},
                      {"quick", row.quick}, {"from", row.from}});
    }
    std::printf("%s\n", nlohmann::json{{"rows", list}}.dump().c_str());
    return;
  }
  double total = 0.0;
  for (const auto& row : rows) {
    std::printf("%-28s %6.0f s  needs %s%s\n    %s\n", row.id.c_str(), row.seconds, row.needs.c_str(),
                row.quick.empty() ? "" : ("; quick: " + row.quick).c_str(), row.what.c_str());
    if (row.from.empty()) total += row.seconds;
  }
  std::printf("expected time of the rows that run without --from: %.0f s on 2 cores\n", total);
}

std::string invocation(const ReproduceArgs& args) {
  std::string text = "nvs reproduce --out " + args.out;
  if (!args.only.empty()) text += " --only " + args.only;
  if (!args.from.empty()) text += " --from " + args.from;
  if (args.rows != NVS_REPRODUCE_ROWS) text += " --rows " + args.rows;
  return text;
}

void run_reproduce(const ReproduceArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Row> rows = selected_rows(read_rows(args.rows), args.only);
  if (args.list) {
    print_list(rows, args.json);
    return;
  }
  if (args.out.empty()) throw InputError("--out: required (the report folder), unless --list");
  RunPlaces places;
  if (!args.from.empty()) {
    if (!std::filesystem::is_directory(args.from)) throw InputError("--from " + args.from + ": no such folder");
    places.from = std::filesystem::absolute(args.from);
    places.from_shown = args.from;
  } else {
    places.from_shown = "runs";
  }
  ensure_directory(args.out, "--out");
  places.out = std::filesystem::absolute(args.out);
  places.out_shown = args.out;
  places.scenes = NVS_SCENES_DIR;

  std::vector<RowResult> results;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    results.push_back(run_row(row, places));
    const RowResult& result = results.back();
    std::fprintf(stderr, "reproduce [%zu/%zu] %-26s %-9s nvs %s, band %s (%.1f s)%s\n", i + 1, rows.size(),
                 row.id.c_str(), result.status.c_str(), value_text(row, result).c_str(), band_text(row.band).c_str(),
                 result.seconds, result.problem.empty() ? "" : ("; " + result.problem).c_str());
  }
  const nlohmann::json summary = summary_json(rows, results, invocation(args), seconds_since(start));
  write_report(places.out, rows, results, summary);
  std::fprintf(stderr, "reproduce: %d pass, %d short, %d need a run; rows' time %.1f s, in all %.1f s; report %s\n",
               summary["passed"].get<int>(), summary["short"].get<int>(), summary["needs_run"].get<int>(),
               summary["seconds"].get<double>(), summary["wall_time_s"].get<double>(),
               (std::filesystem::path(args.out) / "index.html").c_str());
  if (args.json) std::printf("%s\n", summary.dump().c_str());
  if (summary["short"].get<int>() > 0) throw ExitStatus{1};
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  auto* verb = app.add_subcommand("reproduce", "the thesis's results as one report: each number beside the thesis's");
  verb->add_option("--out", args->out, "report folder: index.html, report.md, summary.json, a folder per row");
  verb->add_option("--only", args->only, "rows, comma separated: ids (fig4.8) or figure/section numbers (4.8, 6.4)");
  verb->add_option("--from", args->from, "folder of finished run folders for the long engine rows");
  verb->add_option("--rows", args->rows, "the rows table (TOML)")->capture_default_str();
  verb->add_flag("--list", args->list, "list the rows: id, expected seconds, what each needs");
  verb->add_flag("--json", args->json, "print summary.json on stdout");
  verb->callback([args] { run_reproduce(*args); });
}

}  // namespace nvs::cli
