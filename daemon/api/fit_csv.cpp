// fit_csv.cpp: a two-column CSV of the data directory read into model.fit's points.
#include "api/fit_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <unistd.h>

#include "codec/fields.hpp"
#include "model/param_check.hpp"

namespace spmscan::api {

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& value,
                       const std::string& allowed, const std::string& reason = {}) {
  throw config::FieldError{ParamError{field, value, allowed, reason}};
}

std::string slurp(int fd, const std::string& field) {
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(field, "(read)", "a readable file", std::strerror(errno));
    if (n == 0) return text;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxFitCsvBytes) {
      fail(field, "(size)", "at most " + std::to_string(kMaxFitCsvBytes) + " bytes");
    }
  }
}

// Two finite numbers from one line; false when the line holds no number at all.
bool parse_line(const char* s, const char* end, double out[2], bool* numeric) {
  int got = 0;
  const char* p = s;
  auto skip = [&] {
    while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == ';' || *p == '\r'))
      ++p;
  };
  for (; got < 2; ++got) {
    skip();
    if (p >= end) break;
    char* q = nullptr;
    const std::string token(p, static_cast<std::size_t>(end - p));
    const double v = std::strtod(token.c_str(), &q);
    if (q == token.c_str()) break;
    p += q - token.c_str();
    out[got] = v;
  }
  skip();
  *numeric = got > 0;
  return got == 2 && p >= end && std::isfinite(out[0]) && std::isfinite(out[1]);
}

}  // namespace

FitPoints read_fit_csv(const DataDir& dir, const std::string& client_path, const std::string& field,
                       std::size_t max_points) {
  DataFile f = dir.open(client_path, OpenMode::kRead, field);
  if (!f.ok()) throw config::FieldError{f.error};
  std::string text;
  try {
    text = slurp(f.fd, field);
  } catch (...) {
    ::close(f.fd);
    throw;
  }
  ::close(f.fd);
  FitPoints out;
  std::size_t line_no = 0, pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    ++line_no;
    std::size_t stop = text.find('#', pos);
    if (stop == std::string::npos || stop > nl) stop = nl;
    const char* b = text.data() + pos;
    const char* e = text.data() + stop;
    pos = nl + 1;
    if (std::strspn(std::string(b, e).c_str(), " \t\r,;") == static_cast<std::size_t>(e - b)) {
      continue;  // blank or comment
    }
    double v[2] = {0, 0};
    bool numeric = false;
    if (!parse_line(b, e, v, &numeric)) {
      if (!numeric && out.drive_V.empty() && line_no == 1) continue;  // the header
      fail(field + ":" + std::to_string(line_no), std::string(b, e),
           "two finite numbers: drive_V, displacement_nm");
    }
    if (out.drive_V.size() >= max_points) {
      fail(field, client_path, "at most " + std::to_string(max_points) + " points",
           "model.fit's cap");
    }
    out.drive_V.push_back(v[0]);
    out.displacement_nm.push_back(v[1]);
  }
  return out;
}

}  // namespace spmscan::api
