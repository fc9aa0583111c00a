// logging.cpp: spdlog to stderr — sd-daemon "<N>" level prefixes under journald, timestamps else.
#include "service/logging.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>

#include <sys/stat.h>
#include <unistd.h>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

namespace spmscan::service {

namespace {

/// The %* flag: the sd-daemon priority prefix of a message's level.
class JournalPriority : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    const std::string_view p = prefix(msg.level);
    dest.append(p.data(), p.data() + p.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<JournalPriority>();
  }

 private:
  static std::string_view prefix(spdlog::level::level_enum level) {
    switch (level) {
      case spdlog::level::critical:
        return SD_CRIT;
      case spdlog::level::err:
        return SD_ERR;
      case spdlog::level::warn:
        return SD_WARNING;
      case spdlog::level::info:
        return SD_INFO;
      default:
        return SD_DEBUG;
    }
  }
};

}  // namespace

bool stderr_is_journal() {
  const char* stream = std::getenv("JOURNAL_STREAM");
  if (stream == nullptr) return false;
  unsigned long long dev = 0, ino = 0;
  if (std::sscanf(stream, "%llu:%llu", &dev, &ino) != 2) return false;
  struct stat st {};
  if (::fstat(STDERR_FILENO, &st) != 0) return false;
  return st.st_dev == dev && st.st_ino == ino;
}

Result<bool> set_log_level(const std::string& level, const std::string& field) {
  const auto parsed = spdlog::level::from_str(level);
  // from_str answers "off" for a name it does not know.
  if (parsed == spdlog::level::off && level != "off") {
    return ParamError{field, "\"" + level + "\"",
                      "one of trace, debug, info, warn, error, critical, off", ""};
  }
  spdlog::set_level(parsed);
  return true;
}

Result<bool> setup_logging(const std::string& level, const std::string& field) {
  std::shared_ptr<spdlog::logger> logger;
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  if (stderr_is_journal()) {
    logger = std::make_shared<spdlog::logger>("spmscand",
                                              std::make_shared<spdlog::sinks::stderr_sink_mt>());
    formatter->add_flag<JournalPriority>('*').set_pattern("%*%v");
  } else {
    logger = std::make_shared<spdlog::logger>(
        "spmscand", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
    formatter->set_pattern("%Y-%m-%d %H:%M:%S.%e %^%-5l%$ %v");
  }
  logger->set_formatter(std::move(formatter));
  logger->flush_on(spdlog::level::trace);  // a service's stderr is a pipe: do not hold lines back
  spdlog::set_default_logger(logger);
  return set_log_level(level, field);
}

}  // namespace spmscan::service
