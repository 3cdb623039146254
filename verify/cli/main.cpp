// mfverify: the command line of MFVerify.
//
// Exit codes (every command, and no others: mfv/cli/options.hpp): 0 all checks passed, 1 a check
// failed, 2 bad usage or bad input (or an internal error), 3 a numerical failure reported per particle.
#include "commands.hpp"

#include "mfv/bench/bench_command.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/ranks/ranks.hpp"
#ifdef MFV_WITH_MPI
#include "mfv/verify/ranks/mpi.hpp"
#endif

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace {

/// The commands that run on more than one rank (docs/mpi.md); the others refuse, on every rank.
bool distributed(const std::string& command) { return command == "converge" || command == "run" || command == "eval"; }

/// An error, printed by rank 0 alone. Not an input error: not one of the failures the commands
/// anticipate, a defect of mfverify (or memory exhausted), reported as such; either way the exit
/// code of a command that could not run.
int report_error(bool input_error, const std::string& message) {
  if (mfv::verify::process_ranks().root())
    std::fprintf(stderr, "mfverify: %s%s\n", input_error ? "error: " : "internal error (please report it): ", message.c_str());
  return mfv::cli::exit_code::bad_input;
}

/// The error of this rank: announced to the others (under MPI), then reported.
int fail(bool input_error, const std::string& message) {
  mfv::verify::process_ranks().announce_failure(input_error, message);
  return report_error(input_error, message);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mfv::cli;
#ifdef MFV_WITH_MPI
  const mfv::verify::MpiSession mpi(argc, argv);
#endif
  const auto& ranks = mfv::verify::process_ranks();
  if (!ranks.root()) {
    // Rank 0 alone prints (and writes: the commands' contract).
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) return exit_code::bad_input;
  }
#ifdef __GLIBC__
  // Keep freed memory in the process for the next allocation (up to glibc's largest threshold,
  // 32 MiB per block): the commands allocate and free the same large buffers over and over
  // (neighbour lists, evaluations), and a first-touched page is expensive (docs/design.md,
  // "Performance"). Memory only: no result depends on it.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  CLI::App app{
      "MFVerify: verification and regression harness for the consistency of meshfree (SPH-family)\n"
      "operators. The reference library computes the operators in long double.\n\n"
      "Exit codes: 0 all checks passed, 1 a check failed, 2 bad usage or bad input (or an\n"
      "internal error, reported as such), 3 a numerical failure (e.g. a singular system) reported\n"
      "per particle.",
      "mfverify"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mfverify ") + MFV_VERSION);

  EvalArgs eval;
  register_eval(app, eval);
  GenerateArgs generate;
  register_generate(app, generate);
  SeedTablesArgs seed_tables;
  register_seed_tables(app, seed_tables);
  RunArgs run;
  register_run(app, run);
  BlessArgs bless;
  register_bless(app, bless);
  MutantsArgs mutants;
  register_mutants(app, mutants);
  RandomArgs random;
  register_random(app, random);
  OracleArgs oracle;
  register_oracle(app, oracle);
  ContinuousArgs continuous;
  register_continuous(app, continuous);
  ReportArgs report;
  register_report(app, report);
  ConvergeArgs converge;
  register_converge(app, converge);
  KernelsArgs kernels;
  register_kernels(app, kernels);
  CompareArgs compare;
  register_compare(app, compare);
  HistoryArgs history;
  register_history(app, history);
  BenchArgs bench;
  register_bench(app, bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mfverify: error: %s\nRun 'mfverify --help' or 'mfverify <command> --help'.\n", e.what());
    return exit_code::bad_input;
  }
  try {
    for (const auto* sub : app.get_subcommands()) {
      const std::string name = sub->get_name();
      if (ranks.size() > 1 && !distributed(name))
        throw mfv::InputError(fmt::format("mfverify {} runs on one rank only ({} here): run it without mpiexec (docs/mpi.md)", name,
                                          ranks.size()));
      const int code = [&] {
        if (name == "eval") return eval_command(eval);
        if (name == "generate") return generate_command(generate);
        if (name == "seed-tables") return seed_tables_command(seed_tables);
        if (name == "run") return run_command(run);
        if (name == "bless") return bless_command(bless);
        if (name == "oracle") return oracle_command(oracle);
        if (name == "mutants") return mutants_command(mutants);
        if (name == "random") return random_command(random);
        if (name == "continuous") return continuous_command(continuous);
        if (name == "report") return report_command(report);
        if (name == "converge") return converge_command(converge);
        if (name == "kernels") return kernels_command(kernels);
        if (name == "compare") return compare_command(compare);
        if (name == "history") return history_command(app, history);
        if (name == "bench") return bench_command(bench);
        return static_cast<int>(exit_code::bad_input);
      }();
      ranks.agree();  // the last collective: a rank that failed after every other finished is heard
      return code;
    }
  } catch (const mfv::verify::PeerFailure& e) {
    // Another rank failed (and announced it): its message, naming the rank.
    return report_error(e.input_error, fmt::format("{} (rank {})", e.what(), e.rank));
  } catch (const mfv::InputError& e) {
    return fail(true, e.what());
  } catch (const mfv::UnsupportedError& e) {
    return fail(true, e.what());
  } catch (const std::exception& e) {
    return fail(false, e.what());
  }
  return exit_code::bad_input;
}
