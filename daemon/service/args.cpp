// args.cpp: spmscand's command line — [--config PATH] [--log-level L] [--check-config], by CLI11.
#include "service/args.hpp"

#include <memory>

#include <CLI/CLI.hpp>

namespace spmscan::service {

namespace {

// The command line's options, writing into `a`.
std::unique_ptr<CLI::App> make_app(Args& a) {
  auto app = std::make_unique<CLI::App>(
      "The spmscan real-time scan controller: runs the hysteresis-compensated scan engine and "
      "serves JSON-RPC 2.0 on a Unix socket.",
      "spmscand");
  app->add_option("--config", a.config_path,
                  "configuration file (default: the embedded default, sim driver)")
      ->type_name("PATH");
  app->add_option("--log-level", a.log_level,
                  "trace, debug, info, warn, error, critical or off (overrides the config's "
                  "log_level)")
      ->type_name("LEVEL");
  app->add_flag("--check-config", a.check_config,
                "validate the configuration and the driver options, then exit");
  app->add_flag("--version", a.version, "the version");
  app->set_help_flag("-h,--help", "this text");
  app->footer(
      "Exit status: 0 after SIGTERM/SIGINT (outputs parked), 1 on a runtime failure, 2 on a bad "
      "command line or configuration. SIGHUP reloads the configuration.");
  app->get_formatter()->column_width(22);
  return app;
}

}  // namespace

std::string usage() {
  Args ignored;
  return make_app(ignored)->help();
}

Args parse_args(const std::vector<std::string>& argv) {
  Args a;
  const auto app = make_app(a);
  std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 takes them so
  try {
    app->parse(reversed);
  } catch (const CLI::CallForHelp&) {
    a.help = true;
  } catch (const CLI::ParseError& e) {
    a.error = e.what();
  }
  return a;
}

}  // namespace spmscan::service
