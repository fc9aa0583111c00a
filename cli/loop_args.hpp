// loop_args.hpp: the loop parameters of `spmscan loop …` — from flags, --params files or stdin.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/curve.hpp"
#include "schema/loop_json.hpp"

namespace spmscan::cli {

/// Invalid input on the command line or in a parameter file: exit code 2, one line on stderr.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` broken into lines of at most `width` characters at spaces, for CLI11's help (which
/// indents a description's continuation lines but does not wrap them).
std::string wrapped(const std::string& text, std::size_t width = 64);

/// The one-line message of a rejected loop parameter, e.g.
/// "invalid loop parameter /m = 2: allowed an odd integer 1 … 99"; `source` (e.g. " in p.json")
/// goes after the value.
std::string invalid_parameter_message(const ParamError& e, const std::string& source = "");

/// One loop as given.
struct GivenLoop {
  LoopSpec spec;  ///< plain, composite or family, already validated
};

/// The loop-parameter options shared by every `spmscan loop` subcommand. They are registered on
/// the `loop` command itself, so they are listed once in its help and, because the subcommands
/// fall through to it, may be given before or after the subcommand name.
class LoopArgs {
 public:
  LoopArgs();
  ~LoopArgs();
  LoopArgs(const LoopArgs&) = delete;
  LoopArgs& operator=(const LoopArgs&) = delete;

  /// Adds --params, --family, --param, --phase-tilt-deg and one flag per key of the loop
  /// parameter object to `loop`.
  void add_to(CLI::App& loop);
  /// Every loop given: one per --params object (or array element), flags overriding file values;
  /// with no --params, one loop from the flags over the defaults. Throws UsageError.
  std::vector<GivenLoop> loops() const;
  /// Exactly one loop, for subcommands that take one; throws UsageError otherwise.
  GivenLoop one_loop(const std::string& subcommand) const;
  /// The loop-parameter flags given on the command line, comma-separated (--params is not one of
  /// them); empty when none was given.
  std::string given_flags() const;

 private:
  struct Flag;
  std::vector<std::unique_ptr<Flag>> flags_;
  std::vector<std::string> params_files_;
  std::string family_;
  std::vector<std::string> param_values_;
  double phase_tilt_deg_ = 0.0;
  CLI::Option* phase_tilt_opt_ = nullptr;
  CLI::Option* family_opt_ = nullptr;
  CLI::Option* param_opt_ = nullptr;

  nlohmann::json overlay(nlohmann::json j, const std::string& where) const;
  LoopSpec finish(const nlohmann::json& j, const std::string& source,
                  const std::string& path) const;
};

/// The curve of a validated spec: a Loop, a CompositeLoop or a FamilyCurve.
std::shared_ptr<const Curve> make_curve(const LoopSpec& spec);

/// Opens `path` for writing ("-" is stdout) and writes `text`; throws UsageError on failure.
void write_output(const std::string& path, const std::string& text);

}  // namespace spmscan::cli
