// args.cpp: spmscand's command line — [--config PATH] [--log-level L] [--check-config].
#include "service/args.hpp"

namespace spmscan::service {

const char* usage() {
  return "usage: spmscand [--config PATH] [--log-level LEVEL] [--check-config]\n"
         "       spmscand --help | --version\n"
         "\n"
         "The spmscan real-time scan controller: runs the hysteresis-compensated scan engine and\n"
         "serves JSON-RPC 2.0 on a Unix socket.\n"
         "\n"
         "  --config PATH      configuration file (default: the embedded default, sim driver)\n"
         "  --log-level LEVEL  trace, debug, info, warn, error, critical or off (overrides the\n"
         "                     config's log_level)\n"
         "  --check-config     validate the configuration and the driver options, then exit\n"
         "  --help             this text\n"
         "  --version          the version\n"
         "\n"
         "Exit status: 0 after SIGTERM/SIGINT (outputs parked), 1 on a runtime failure, 2 on a\n"
         "bad command line or configuration. SIGHUP reloads the configuration.\n";
}

Args parse_args(const std::vector<std::string>& argv) {
  Args a;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    // An option with a value, as "--name VALUE" or "--name=VALUE"; false when arg is another.
    auto value = [&](const std::string& name, std::string* out) {
      if (arg == name) {
        if (i + 1 >= argv.size()) {
          a.error = name + " needs a value";
        } else {
          *out = argv[++i];
        }
        return true;
      }
      if (arg.rfind(name + "=", 0) == 0) {
        *out = arg.substr(name.size() + 1);
        return true;
      }
      return false;
    };
    const bool took_value = value("--config", &a.config_path) || value("--log-level", &a.log_level);
    if (took_value) {
      if (!a.error.empty()) return a;
      continue;
    }
    if (arg == "--check-config") {
      a.check_config = true;
    } else if (arg == "--help" || arg == "-h") {
      a.help = true;
    } else if (arg == "--version") {
      a.version = true;
    } else {
      a.error = "unknown argument \"" + arg + "\"";
      return a;
    }
  }
  return a;
}

}  // namespace spmscan::service
