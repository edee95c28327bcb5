#include "cli/reproduce_report.hpp"

#include "common/atomic_file.hpp"
#include "common/number_format.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

namespace nvs::cli::reproduce {

namespace fs = std::filesystem;

namespace {

std::string significant(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string seconds_text(double seconds) {
  if (seconds < 100.0) return significant(seconds, seconds < 10.0 ? 2 : 3);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f", seconds);
  return buffer;
}

std::string html(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A Markdown table cell: pipes escaped, no line breaks.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int shift : {18, 12, 6, 0}) out += alphabet[(n >> shift) & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned n = (static_cast<unsigned char>(bytes[i]) << 16) | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += alphabet[(n >> 18) & 63];
    out += alphabet[(n >> 12) & 63];
    out += two ? alphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The number with what qualifies it: a smaller version than the thesis's, or why there is none.
std::string value_with_qualifier(const Row& row, const RowResult& result) {
  std::string text = value_text(row, result);
  if (result.status == "needs-run") return "needs a run";
  if (!row.quick.empty() && result.value) text += " (quick: " + row.quick + ")";
  if (!result.problem.empty()) text += " (" + result.problem + ")";
  return text;
}

const char* page_style =
    "body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top}"
    "th{background:#eee}td.pass{background:#dfd}td.short{background:#fdd}td.needs-run{background:#ffd}"
    "code{font-size:85%;word-break:break-all}figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}"
    "section{border-top:1px solid #ccc;margin-top:1.5em}";

std::string html_table(const std::vector<Row>& rows, const std::vector<RowResult>& results) {
  std::ostringstream page;
  page << "<table id=\"rows\">\n<thead><tr><th>row</th><th>what</th><th>thesis</th><th>band</th><th>nvs</th>"
          "<th>status</th><th>command</th><th>seconds</th></tr></thead>\n<tbody>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const RowResult& result = results[i];
    page << "<tr><td><a href=\"#" << html(row.id) << "\">" << html(row.id) << "</a></td><td>" << html(row.what)
         << "</td><td>" << html(row.thesis) << (row.note.empty() ? "" : " <em>(" + html(row.note) + ")</em>")
         << "</td><td>" << html(band_text(row.band)) << "</td><td>" << html(value_with_qualifier(row, result))
         << "</td><td class=\"" << result.status << "\">" << result.status << "</td><td><code>"
         << html(result.command) << "</code></td><td>" << (result.status == "needs-run" ? "-" : seconds_text(result.seconds))
         << "</td></tr>\n";
  }
  page << "</tbody>\n</table>\n";
  return page.str();
}

std::string html_section(const fs::path& out, const Row& row, const RowResult& result) {
  std::ostringstream page;
  page << "<section id=\"" << html(row.id) << "\">\n<h2>" << html(row.id) << ": " << html(row.what) << "</h2>\n"
       << "<p>Thesis: " << html(row.thesis) << ". nvs: <strong>" << html(value_with_qualifier(row, result))
       << "</strong>, " << result.status << ". Band " << html(band_text(row.band)) << ": " << html(row.band.source)
       << ".</p>\n";
  if (!row.note.empty()) page << "<p>Note: " << html(row.note) << ".</p>\n";
  page << "<p>Command (" << (result.status == "needs-run" ? "not run" : seconds_text(result.seconds) + " s")
       << "): <code>" << html(result.command) << "</code></p>\n";
  for (const auto& figure : result.figures) {
    page << "<figure><img alt=\"" << html(figure.caption) << "\" src=\"data:image/svg+xml;base64,"
         << base64(read_text(out / figure.svg)) << "\">\n<figcaption>" << html(figure.caption) << " Made by <code>"
         << html(result.command) << "</code> in " << seconds_text(result.seconds) << " s. <a href=\""
         << html(figure.svg) << "\">SVG</a>, <a href=\"" << html(figure.csv) << "\">CSV</a> of what it plots."
         << "</figcaption></figure>\n";
  }
  page << "</section>\n";
  return page.str();
}

std::string markdown(const std::vector<Row>& rows, const std::vector<RowResult>& results, const nlohmann::json& summary) {
  std::ostringstream md;
  md << "# What nvs reproduces of \"Newton vs Stokes\"\n\n"
     << summary["passed"].get<int>() << " pass, " << summary["short"].get<int>() << " fall short, "
     << summary["needs_run"].get<int>() << " need a run; the rows' own time " << seconds_text(summary["seconds"].get<double>())
     << " s. Made by `" << summary["invocation"].get<std::string>() << "`; figures in index.html.\n\n"
     << "| row | what | thesis | band | nvs | status | command | seconds |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const RowResult& result = results[i];
    md << "| " << cell(row.id) << " | " << cell(row.what) << " | " << cell(row.thesis)
       << (row.note.empty() ? "" : " (" + cell(row.note) + ")") << " | " << cell(band_text(row.band)) << " | "
       << cell(value_with_qualifier(row, result)) << " | " << result.status << " | `" << cell(result.command) << "` | "
       << (result.status == "needs-run" ? "-" : seconds_text(result.seconds)) << " |\n";
  }
  return md.str();
}

}  // namespace

std::string band_text(const Band& band) {
  std::string text;
  if (band.min && band.max) {
    text = "[";
    text += format_double(*band.min) + ", " + format_double(*band.max) + "]";
  } else {
    text = band.min ? ">= " : "<= ";
    text += format_double(band.min ? *band.min : *band.max);
  }
  return text;
}

std::string value_text(const Row& row, const RowResult& result) {
  return result.value ? significant(*result.value, row.digits) : "-";
}

nlohmann::json summary_json(const std::vector<Row>& rows, const std::vector<RowResult>& results,
                            const std::string& invocation, double wall_time_s) {
  nlohmann::json list = nlohmann::json::array();
  int passed = 0, fell_short = 0, needs_run = 0;
  double seconds = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const RowResult& result = results[i];
    passed += result.status == "pass";
    fell_short += result.status == "short";
    needs_run += result.status == "needs-run";
    seconds += result.seconds;
    nlohmann::json figures = nlohmann::json::array();
    for (const auto& f : result.figures) figures.push_back({{"svg", f.svg}, {"csv", f.csv}, {"caption", f.caption}});
    list.push_back({{"id", row.id},
                    {"what", row.what},
                    {"thesis", row.thesis},
                    {"band", band_text(row.band)},
                    {"band_min", row.band.min ? nlohmann::json(*row.band.min) : nlohmann::json(nullptr)},
                    {"band_max", row.band.max ? nlohmann::json(*row.band.max) : nlohmann::json(nullptr)},
                    {"band_source", row.band.source},
                    {"nvs", result.value ? nlohmann::json(*result.value) : nlohmann::json(nullptr)},
                    {"status", result.status},
                    {"command", result.command},
                    {"seconds", result.seconds},
                    {"quick", row.quick},
                    {"note", row.note},
                    {"problem", result.problem},
                    {"figures", figures}});
  }
  return {{"rows", list},        {"passed", passed},   {"short", fell_short},         {"needs_run", needs_run},
          {"seconds", seconds},  {"wall_time_s", wall_time_s}, {"invocation", invocation}};
}

void write_report(const fs::path& out, const std::vector<Row>& rows, const std::vector<RowResult>& results,
                  const nlohmann::json& summary) {
  write_json_atomically(out / "summary.json", summary);
  write_file_atomically(out / "report.md", markdown(rows, results, summary));
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>nvs reproduce: Newton vs Stokes</title>\n<style>" << page_style << "</style>\n</head>\n<body>\n"
       << "<h1>What nvs reproduces of \"Newton vs Stokes\"</h1>\n<p>" << summary["passed"].get<int>() << " pass, "
       << summary["short"].get<int>() << " fall short, " << summary["needs_run"].get<int>()
       << " need a run; the rows' own time " << seconds_text(summary["seconds"].get<double>()) << " s. Made by <code>"
       << html(summary["invocation"].get<std::string>()) << "</code>. Each row's folder holds the JSON its command "
       << "printed (stdout.json), its messages (stderr.txt), and its figures' SVG and CSV.</p>\n"
       << html_table(rows, results);
  for (std::size_t i = 0; i < rows.size(); ++i) page << html_section(out, rows[i], results[i]);
  page << "</body>\n</html>\n";
  write_file_atomically(out / "index.html", page.str());
}

}  // namespace nvs::cli::reproduce
