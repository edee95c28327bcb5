// `nvs coarsen1d ensemble` and `nvs coarsen1d combine`: tau_N experiments (thesis section 4.5).
#include "cli/coarsen1d_options.hpp"
#include "cli/commands.hpp"
#include "coarsen1d/ensemble.hpp"
#include "coarsen1d/ensemble_defaults.hpp"
#include "coarsen1d/ensemble_statistics.hpp"
#include "common/atomic_file.hpp"
#include "common/combine_shards.hpp"
#include "common/ensemble_runner.hpp"

#include <charconv>
#include <memory>
#include <sstream>

namespace nvs::cli {

namespace {

nlohmann::json tolerance_basis(const RunOptions& run) {
  if (run.rtol == default_ensemble_rtol && run.integrator == default_ensemble_integrator) {
    return default_ensemble_tolerance_basis;
  }
  return "chosen by the user (--rtol/--integrator)";
}

std::string summary_text(const nlohmann::json& summary) {
  std::ostringstream text;
  text << "coarsen1d ensemble: " << summary["runs"] << " runs from N0 = " << summary["heaps"];
  if (!summary["exponent"].is_null()) {
    text << ": tau_N ~ N^p with p = " << summary["exponent"].get<double>() << ", 95% interval ["
         << summary["exponent_ci95"][0].get<double>() << ", " << summary["exponent_ci95"][1].get<double>()
         << "] over N = " << summary["fit_range"][0] << ".." << summary["fit_range"][1];
  }
  text << " (" << summary["wall_time_s"].get<double>() << " s)\n";
  if (const auto failed = summary.value("failed_realisations", nlohmann::json::object()); !failed.empty()) {
    text << "warning: " << failed.size() << " realisation(s) stopped on a solver failure and are left out of every statistic "
         << "(summary.json: failed_realisations), the first: " << failed.begin().key() << ": " << failed.begin()->get<std::string>() << "\n";
  }
  return text.str();
}

}  // namespace

void add_ensemble_commands(CLI::App& group) {
  struct Options {
    ModelOptions model;
    int runs = 0;
    int heaps = 0;
    long long seed = -1;
    unsigned threads = 0;
    std::string shard = "0/1";
    std::string fit_range = "3:50";
    std::string out, resume;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* verb = group.add_subcommand("ensemble", "tau_N statistics over many realisations");
  verb->add_option("--runs", o->runs, "number of realisations (required unless --resume)");
  verb->add_option("--heaps", o->heaps, "initial number of heaps N0 (required unless --resume)");
  verb->add_option("--seed", o->seed, "seed; realisation k uses stream (seed, k) (required unless --resume)");
  add_model_options(verb, o->model, false);
  verb->add_option("--threads", o->threads, "worker threads (default: all cores); results do not depend on it");
  verb->add_option("--shard", o->shard, "I/K: compute only realisations I, I+K, I+2K, ...")->capture_default_str();
  verb->add_option("--fit-range", o->fit_range, "NMIN:NMAX of the power-law fit")->capture_default_str();
  verb->add_option("--out", o->out, "output folder (required unless --resume); finished batches go to OUT/partial/ as the run goes");
  verb->add_option("--resume", o->resume, "continue the interrupted ensemble in this folder (its experiment is read from it)");
  verb->add_flag("--json", o->json, "print summary.json on stdout");
  verb->callback([o, verb] {
    if (!o->resume.empty()) {
      require_only_run_options(*verb, o->resume);
      BatchJournal journal = BatchJournal::resume(o->resume);
      EnsembleSpec spec = ensemble_spec<LandscapeEnsemble>(journal.experiment(), o->resume + "/partial/journal.json");
      spec.threads = o->threads;
      const EnsembleData data = run_ensemble<LandscapeEnsemble>(spec, &journal);
      write_ensemble_raw<LandscapeEnsemble>(data, o->resume);
      const nlohmann::json summary = write_ensemble_statistics(data, o->resume, tolerance_basis(spec.run));
      journal.remove();
      report(o->json, summary, summary_text(summary));
      return;
    }
    for (const char* name : {"--runs", "--heaps", "--seed", "--out"}) {
      if (verb->count(name) == 0) throw InputError(std::string(name) + " is required (or --resume DIR)");
    }
    EnsembleSpec spec;
    if (o->runs < 1) throw InputError("--runs = " + std::to_string(o->runs) + ": need at least 1 run");
    if (o->heaps < 1) throw InputError("--heaps = " + std::to_string(o->heaps) + ": need at least 1 heap");
    if (o->seed < 0) throw InputError("--seed = " + std::to_string(o->seed) + ": must be a non-negative integer");
    spec.runs = o->runs;
    spec.seed = static_cast<std::uint64_t>(o->seed);
    spec.threads = o->threads;
    spec.params = model_params(o->model, false);
    check_distribution(o->model);
    spec.initial = {o->heaps, parse_distribution(o->model.dist, "--dist"), o->model.sigma, 1.0};
    spec.run = run_options(o->model, default_ensemble_rtol, default_ensemble_integrator);
    const auto [shard_index, shard_count] = parse_shard(o->shard);
    spec.shard_index = shard_index;
    spec.shard_count = shard_count;
    const auto [fit_min, fit_max] = parse_integer_pair(o->fit_range, ':', "--fit-range");
    if (fit_min < 2 || fit_max <= fit_min) {
      throw InputError("--fit-range '" + o->fit_range + "': need 2 <= NMIN < NMAX");
    }
    spec.fit_min = fit_min;
    spec.fit_max = fit_max;
    ensure_directory(o->out, "--out");
    BatchJournal journal = start_journal<LandscapeEnsemble>(o->out, spec);
    const EnsembleData data = run_ensemble<LandscapeEnsemble>(spec, &journal);
    write_ensemble_raw<LandscapeEnsemble>(data, o->out);
    const nlohmann::json summary = write_ensemble_statistics(data, o->out, tolerance_basis(spec.run));
    journal.remove();
    report(o->json, summary, summary_text(summary));
  });

  struct CombineOptions {
    std::vector<std::string> dirs;
    std::string out;
    bool json = false;
  };
  auto c = std::make_shared<CombineOptions>();
  auto* combine = group.add_subcommand("combine", "merge ensemble shard folders into one experiment");
  combine->add_option("dirs", c->dirs, "shard folders written by ensemble --shard I/K")->required();
  combine->add_option("--out", c->out, "output folder")->required();
  combine->add_flag("--json", c->json, "print summary.json on stdout");
  combine->callback([c] {
    std::vector<std::filesystem::path> dirs(c->dirs.begin(), c->dirs.end());
    const EnsembleData data = combine_shards<LandscapeEnsemble>(dirs);
    ensure_directory(c->out, "--out");
    write_ensemble_raw<LandscapeEnsemble>(data, c->out);
    const nlohmann::json summary = write_ensemble_statistics(data, c->out, tolerance_basis(data.spec.run));
    report(c->json, summary, summary_text(summary));
  });
}

}  // namespace nvs::cli
