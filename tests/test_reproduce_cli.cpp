// `nvs reproduce` (issue 27, docs/reproduce.md), run as a separate process in a fresh folder:
// (1) on a small --only set (the plate rows and Fig. 6.4, with its figure) the report is written:
//     index.html holds the table with a row per result, each with a command, and every file the page
//     names (figures' SVG and CSV) exists in the report folder; report.md has the same table;
//     summary.json has rows with the contract keys and the counts; --json prints that summary;
// (2) a row whose band no number can meet (from --rows FILE) falls short: exit 1, report still written;
// (3) a row from a run folder is needs-run without --from and reads the folder with it;
// (4) bad input exits 2 naming the value: an unknown --only id (listing the valid ones), a missing
//     --from folder, an unknown key in the rows file, no --out; --list names every row.
#include "cli_sandbox.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <regex>
#include <set>

namespace {

using namespace nvs::test;
using nlohmann::json;

// A rows table of one quick row whose band is `band` (a TOML inline table).
std::string one_row(const std::string& band) {
  return "[[row]]\nid = \"eq6.8\"\nwhat = \"plate coefficient\"\nthesis = \"0.00406\"\n"
         "band = " + band + "\ncommand = \"plate coefficient --kind plate --json\"\n"
         "value = { json = \"/coefficient\" }\nseconds = 1\n";
}

int count_of(const std::string& text, const std::string& part) {
  int count = 0;
  for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

}  // namespace

TEST_CASE("reproduce writes the page, the table and the summary for an --only set", "[reproduce][cli]") {
  Sandbox box;
  const Outcome o = box.nvs("reproduce --out " + quoted(box.dir / "report") + " --only 6.4,fig6.4 --json", true);
  INFO("stderr: " << o.err);
  REQUIRE(o.status == 0);
  const json summary = json::parse(o.out);
  const fs::path report = box.dir / "report";
  CHECK(json::parse(read_text(report / "summary.json")) == summary);

  const json& rows = summary["rows"];
  REQUIRE(rows.size() == 8);  // seven sec6.4 rows and fig6.4
  CHECK(summary["passed"] == 8);
  CHECK(summary["short"] == 0);
  CHECK(summary["needs_run"] == 0);
  std::set<std::string> ids;
  for (const auto& row : rows) {
    for (const char* key : {"id", "what", "thesis", "band", "nvs", "status", "command", "seconds"}) {
      INFO("row " << row.dump() << " key " << key);
      CHECK(row.contains(key));
    }
    CHECK(row["command"].get<std::string>().starts_with("nvs "));
    ids.insert(row["id"].get<std::string>());
  }
  CHECK(ids.count("sec6.4-coefficient-plate") == 1);
  CHECK(ids.count("fig6.4") == 1);
  // A progress line per row on stderr.
  CHECK(count_of(o.err, "reproduce [") == 8);

  const std::string page = read_text(report / "index.html");
  REQUIRE(page.starts_with("<!DOCTYPE html>"));
  CHECK(page.find("</html>") != std::string::npos);
  const auto table_start = page.find("<table id=\"rows\">");
  const auto table_end = page.find("</table>");
  REQUIRE(table_start != std::string::npos);
  REQUIRE(table_end > table_start);
  const std::string table = page.substr(table_start, table_end - table_start);
  const auto body = table.substr(table.find("<tbody>"));
  CHECK(count_of(body, "<tr>") == 8);
  CHECK(count_of(body, "</tr>") == 8);
  CHECK(count_of(body, "<code>nvs ") == 8);  // every row has its command
  for (const auto& id : ids) CHECK(page.find("<section id=\"" + id + "\">") != std::string::npos);

  // Every file the page names is in the report folder; Fig. 6.4's figure is embedded with its CSV beside it.
  const std::regex link("href=\"([^\"#][^\"]*)\"");
  int files = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    INFO("the page names " << name);
    CHECK(fs::is_regular_file(report / name));
    ++files;
  }
  CHECK(files == 2);
  CHECK(page.find("href=\"fig6.4/field.svg\"") != std::string::npos);
  CHECK(page.find("href=\"fig6.4/field.csv\"") != std::string::npos);
  CHECK(page.find("src=\"data:image/svg+xml;base64,") != std::string::npos);

  const std::string md = read_text(report / "report.md");
  CHECK(md.find("| row | what | thesis | band | nvs | status | command | seconds |") != std::string::npos);
  CHECK(count_of(md, "| pass |") == 8);
}

TEST_CASE("a row that falls short makes the exit status 1, and the report is still written", "[reproduce][cli]") {
  Sandbox box;
  const fs::path rows = box.write("rows.toml", one_row("{ max = 0.001, source = \"impossible\" }"));
  const Outcome o = box.nvs("reproduce --rows " + quoted(rows) + " --out " + quoted(box.dir / "report") + " --json");
  INFO("stderr: " << o.err);
  REQUIRE(o.status == 1);
  const json summary = json::parse(o.out);
  CHECK(summary["short"] == 1);
  CHECK(summary["rows"][0]["status"] == "short");
  CHECK(summary["rows"][0]["nvs"].get<double>() == Approx(0.00406).epsilon(1e-3));
  CHECK(fs::is_regular_file(box.dir / "report" / "index.html"));
  CHECK(read_text(box.dir / "report" / "report.md").find("| short |") != std::string::npos);

  const fs::path passing = box.write("pass.toml", one_row("{ min = 0.004, max = 0.0041, source = \"rounding\" }"));
  CHECK(box.nvs("reproduce --rows " + quoted(passing) + " --out " + quoted(box.dir / "r2")).status == 0);
}

TEST_CASE("a row from a run folder needs a run without --from and reads the folder with it", "[reproduce][cli]") {
  Sandbox box;
  const fs::path rows = box.write("rows.toml",
                                  "[[row]]\nid = \"fig6.2\"\nwhat = \"nodal share\"\nthesis = \"most\"\n"
                                  "band = { min = 0.5, source = \"most\" }\nfrom = \"gamma4\"\n"
                                  "make = [\"dem run {scenes}/chladni_plate_gamma4_dense.toml --out {from}\"]\n"
                                  "value = { csv = \"{from}/plate_pattern.csv\", column = \"near_nodal_lines\" }\n"
                                  "seconds = 1\n");
  const Outcome without = box.nvs("reproduce --rows " + quoted(rows) + " --out " + quoted(box.dir / "a") + " --json");
  INFO("stderr: " << without.err);
  REQUIRE(without.status == 0);
  const json a = json::parse(without.out);
  CHECK(a["needs_run"] == 1);
  CHECK(a["rows"][0]["status"] == "needs-run");
  CHECK(a["rows"][0]["nvs"].is_null());
  CHECK(a["rows"][0]["command"].get<std::string>().find("nvs dem run data/scenes/chladni_plate_gamma4_dense.toml --out runs/gamma4") == 0);

  fs::create_directories(box.dir / "runs" / "gamma4");
  box.write("runs/gamma4/plate_pattern.csv", "time,near_nodal_lines,near_antinodes\n0,0.33,0.13\n4,0.637,0.063\n");
  const Outcome with = box.nvs("reproduce --rows " + quoted(rows) + " --out " + quoted(box.dir / "b") + " --from " +
                               quoted(box.dir / "runs") + " --json");
  INFO("stderr: " << with.err);
  REQUIRE(with.status == 0);
  const json b = json::parse(with.out);
  CHECK(b["rows"][0]["status"] == "pass");
  CHECK(b["rows"][0]["nvs"].get<double>() == 0.637);
}

TEST_CASE("reproduce refuses bad input with exit 2, naming the value", "[reproduce][cli]") {
  Sandbox box;
  const std::string out = " --out " + quoted(box.dir / "report");
  require_input_error(box.nvs("reproduce --only 4.8,9.99" + out), {"'9.99'", "fig4.8", "sec6.4-R-plate-2x2"});
  require_input_error(box.nvs("reproduce --from " + quoted(box.dir / "no-runs") + out), {"--from", "no-runs"});
  require_input_error(box.nvs("reproduce"), {"--out"});
  const fs::path unknown = box.write("rows.toml", one_row("{ max = 1, source = \"s\" }") + "colour = \"red\"\n");
  require_input_error(box.nvs("reproduce --rows " + quoted(unknown) + out), {"rows.toml:9", "row 'eq6.8'", "'colour'", "unknown key"});
  require_input_error(box.nvs("reproduce --rows " + quoted(box.dir / "none.toml") + out), {"--rows", "none.toml"});
  CHECK_FALSE(fs::exists(box.dir / "report" / "index.html"));
}

TEST_CASE("reproduce --list names every row with its expected time and needs", "[reproduce][cli]") {
  Sandbox box;
  const Outcome o = box.nvs("reproduce --list --json");
  REQUIRE(o.status == 0);
  const json list = json::parse(o.out);
  std::set<std::string> ids;
  for (const auto& row : list["rows"]) {
    ids.insert(row["id"].get<std::string>());
    CHECK(row.contains("seconds"));
    CHECK(row.contains("needs"));
  }
  for (const char* id : {"fig4.7", "fig4.8", "fig4.9", "sec4.6-N-of-t", "sec4.7", "fig4.13", "fig4.14", "fig4.15",
                         "sec6.4-coefficient-plate", "sec6.4-coefficient-membrane", "sec6.4-R-plate-2x2",
                         "sec6.4-R-plate-1x1", "sec6.4-R-membrane-2x2", "sec6.4-R-membrane-1x1", "sec6.4-mylar-in-air",
                         "sec6.2-f22", "fig6.2", "fig6.4", "fig6.5", "sec5.2-B", "sec5.2-tau-p", "sec3.4-repose"}) {
    INFO("row " << id);
    CHECK(ids.count(id) == 1);
  }
  const Outcome text = box.nvs("reproduce --list --only 4.8");
  REQUIRE(text.status == 0);
  CHECK(text.out.find("fig4.8") != std::string::npos);
  CHECK(text.out.find("fig4.9") == std::string::npos);
}
