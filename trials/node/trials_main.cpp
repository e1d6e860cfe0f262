// usar_trials: runs a study (trials/config/*.yaml) of the thesis's chapter-5
// experiment headless and writes a results folder: one CSV per trial, the
// aggregate tables, SVG plots and a one-page report.
//
//   usar_trials [--study thesis|ours|quick|fleet_sweep|robustness|robustness_noise|FILE] [--out DIR] [--parallel N]
//               [--domain-base N] [--report-only] [--keep-logs] [--record] [--digest] [--secure]
//
// Each trial is the real system on its own DDS domain, in lockstep: usar_sim
// (the trial's world file), one usar_controller hosting every robot,
// usar_intervention, usar_bridge (network servers off) and, for teleoperated
// and blending trials, usar_operator (the simulated operator, which sees only
// what the console shows). The runner itself reads ground truth
// (rt/usar/truth/robots: poses and the commands the sim applied), the bridge's victim registry
// and interaction counts, and computes the metrics (trials/core/metrics.h).
// The study is StudyRunner's (trials/node/study_runner.h), each trial TrialRunner's
// (trials/node/trial_runner.h); this file only reads the command line.
#include <cstdlib>
#include <string>
#include <vector>

#include "system/node/node_main.h"
#include "trials/node/study_runner.h"

namespace {

constexpr const char* kUsage =
    "usage: usar_trials [--study thesis|ours|quick|fleet_sweep|robustness|robustness_noise|FILE] [--out DIR] [--parallel N]\n"
    "                   [--domain-base N | --domains A,B] [--report-only] [--keep-logs] [--record] [--secure]\n"
    "Runs a study of the thesis's chapter-5 experiment (lockstep, headless) and writes\n"
    "DIR (default results/<study>): trials/*.csv, tables.md, plots/*.svg, report.md.";

std::string trials_config_dir() {
  if (const char* d = std::getenv("USAR_TRIALS_CONFIG_DIR")) return d;
  return USAR_TRIALS_CONFIG_DIR;
}

}  // namespace

int main(int argc, char** argv) {
  return usar::node::run("trials", [&] {
    usar::trials::StudyOptions o;
    o.config_dir = trials_config_dir();
    usar::cli::ArgParser parser(kUsage);
    parser.option("--study", "thesis|ours|quick|fleet_sweep|robustness|robustness_noise|FILE", "the study (default: thesis)", o.study)
        .flag("--quick", "the same as --study quick", [&] { o.study = "quick"; })
        .option("--out", "DIR", "the results folder (default: results/<study>)", o.out)
        .option("--parallel", "N", "trials run at once (default: the study's)", o.parallel)
        .option("--domain-base", "N", "parallel slot s runs its trials on DDS domain N + s (default: 60)",
                o.domain_base)
        .option("--domains", "A,B", "the DDS domain of each parallel slot (instead of --domain-base)",
                [&](const std::string& v) {
                  for (const auto& d : usar::cli::split_list(v)) o.domains.push_back(usar::cli::to_int(d));
                })
        .flag("--report-only", "rewrite the tables, plots and report from DIR/trials/*.csv", o.report_only)
        .flag("--keep-logs", "keep every trial's logs (failed trials keep theirs anyway)", o.keep_logs)
        .flag("--record", "record every trial's DDS samples to DIR/trials/<trial>.mcap (docs/recording.md)", o.record)
        .flag("--digest",
              "lockstep digests of what each trial's operator and runner decided from, tick by tick, to "
              "DIR/digests/<trial>/ (compare two runs with usar_lockstep_diff; docs/trials.md)",
              o.digest)
        .flag("--secure",
              "DDS Security for every trial: each process its own identity, made in DIR/security (or the study "
              "profile's dds.security.dir) by system/security/usar-security trials-kit (docs/trials.md)",
              o.secure);
    if (!parser.parse(argc, argv)) return 0;
    o.command = "usar_trials";
    for (int i = 1; i < argc; ++i) o.command += std::string(" ") + argv[i];
    return usar::trials::StudyRunner(o).run();
  });
}
