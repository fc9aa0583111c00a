// table.cpp: reading columns of numbers — separator detection, header and comment lines, errors.
#include "table.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <string_view>

#include "loop_args.hpp"

namespace spmscan::cli {
namespace {

constexpr double kEmpty = std::numeric_limits<double>::quiet_NaN();

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && blank(s.back()))
    s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
  return s;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> cells;
  if (sep != ' ') {
    for (std::size_t at = 0;;) {
      const std::size_t end = line.find(sep, at);
      cells.push_back(trim(line.substr(at, end == std::string_view::npos ? end : end - at)));
      if (end == std::string_view::npos) break;
      at = end + 1;
    }
    return cells;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r'))
      ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r')
      ++i;
    if (i > start) cells.push_back(trim(line.substr(start, i - start)));
  }
  return cells;
}

enum class Cell { kEmpty, kNumber, kNotFinite, kText };

// The whole cell must be one number (a leading '+' is allowed).
Cell parse(std::string_view s, double* v) {
  *v = kEmpty;
  if (s.empty()) return Cell::kEmpty;
  if (s.front() == '+' && s.size() > 1 && s[1] != '-') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  if (r.ec == std::errc::result_out_of_range) return Cell::kNotFinite;
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return Cell::kText;
  return std::isfinite(*v) ? Cell::kNumber : Cell::kNotFinite;
}

// A cell as it is quoted in a message: at most 40 characters.
std::string quoted(std::string_view s) {
  return "\"" + std::string(s.substr(0, 40)) + (s.size() > 40 ? "…" : "") + "\"";
}

std::string read_all(const std::string& path) {
  if (path == "-") return {std::istreambuf_iterator<char>(std::cin), {}};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("cannot read " + path + ": " + std::strerror(errno));
  return {std::istreambuf_iterator<char>(in), {}};
}

bool same_ascii_case_blind(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c + 32) : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

}  // namespace

int Table::named(const std::string& name) const {
  if (static_cast<int>(header.size()) != width()) return 0;
  for (int c = 0; c < width(); ++c) {
    if (same_ascii_case_blind(header[static_cast<std::size_t>(c)], name)) return c + 1;
  }
  return 0;
}

bool Table::numeric(int c) const {
  if (c < 1 || c > width()) return false;
  for (double v : columns[static_cast<std::size_t>(c - 1)])
    if (!std::isnan(v)) return true;
  return false;
}

int Table::last_numeric(int before) const {
  for (int c = std::min(before, width() + 1) - 1; c >= 1; --c)
    if (numeric(c)) return c;
  return 0;
}

std::string Table::where(std::size_t row) const {
  return source + " line " + std::to_string(lines[row]);
}

void Table::check_column(int c, const std::string& option) const {
  if (c < 1 || c > width()) {
    throw UsageError("invalid option " + option + " = " + std::to_string(c) + ": allowed 1 … " +
                     std::to_string(width()) + " (" + source + " has " + std::to_string(width()) +
                     (width() == 1 ? " column)" : " columns)"));
  }
  if (!numeric(c)) {
    throw UsageError("invalid option " + option + " = " + std::to_string(c) + ": column " +
                     std::to_string(c) + " of " + source + " is empty on every row");
  }
}

std::vector<double> Table::values(int c, const std::vector<std::size_t>& rows) const {
  const std::vector<double>& col = columns[static_cast<std::size_t>(c - 1)];
  std::vector<double> v;
  v.reserve(rows.size());
  for (std::size_t r : rows) {
    if (std::isnan(col[r])) {
      throw UsageError(where(r) + ", column " + std::to_string(c) + ": empty cell");
    }
    v.push_back(col[r]);
  }
  return v;
}

Table read_table(const std::string& path) {
  return parse_table(read_all(path), path == "-" ? "stdin" : path);
}

Table parse_table(const std::string& text, const std::string& source) {
  Table t;
  t.source = source;
  bool separator_known = false;
  int first_row_line = 0, last_header_line = 0;
  std::string last_header;
  std::string_view rest(text);
  for (int line_no = 1; !rest.empty(); ++line_no) {
    const std::size_t eol = rest.find('\n');
    const std::string_view raw = rest.substr(0, eol);
    rest.remove_prefix(eol == std::string_view::npos ? rest.size() : eol + 1);
    const std::string_view line = trim(raw);
    if (line.empty() || raw.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    if (raw[raw.find_first_not_of(" \t")] == '#') continue;
    if (!separator_known) {
      t.separator = raw.find(';') != std::string_view::npos   ? ';'
                    : raw.find(',') != std::string_view::npos ? ','
                                                              : ' ';
      separator_known = true;
    }
    const std::vector<std::string_view> cells = split(raw, t.separator);
    const auto fail = [&](std::size_t c, const std::string& what) {
      return UsageError(t.source + " line " + std::to_string(line_no) + ", column " +
                        std::to_string(c + 1) + ": " + quoted(cells[c]) + " " + what);
    };
    std::vector<double> values(cells.size());
    if (t.columns.empty()) {  // before the first row: a header line, or the first row
      int numbers = 0;
      std::size_t first_text = cells.size();
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const Cell k = parse(cells[c], &values[c]);
        numbers += k == Cell::kNumber || k == Cell::kNotFinite;
        if (k == Cell::kText && first_text == cells.size()) first_text = c;
      }
      if (numbers == 0) {
        t.header.assign(cells.begin(), cells.end());
        last_header_line = line_no;
        last_header = quoted(trim(raw));
        continue;
      }
      if (first_text < cells.size()) {
        throw fail(first_text,
                   "is not a number (a header line holds no numbers; start a comment with #)");
      }
      t.columns.resize(cells.size());
      first_row_line = line_no;
    } else if (static_cast<int>(cells.size()) != t.width()) {
      throw UsageError(t.source + " line " + std::to_string(line_no) + ": " +
                       std::to_string(cells.size()) + " columns, but the first row (line " +
                       std::to_string(first_row_line) + ") has " + std::to_string(t.width()));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const Cell k = parse(cells[c], &values[c]);
      if (k == Cell::kText) throw fail(c, "is not a number");
      if (k == Cell::kNotFinite) throw fail(c, "is not a finite number");
      t.columns[c].push_back(values[c]);
    }
    t.lines.push_back(line_no);
  }
  if (t.rows() == 0 && last_header_line == 0) {
    throw UsageError(t.source + " holds no rows of numbers");
  }
  if (t.rows() == 0) {
    const std::string sep =
        t.separator == ' ' ? "whitespace" : std::string("'") + t.separator + "'";
    throw UsageError(t.source +
                     " holds no rows of numbers: every line was read as a header (cells " +
                     "separated by " + sep + ", from the first line), the last one line " +
                     std::to_string(last_header_line) + ": " + last_header);
  }
  return t;
}

}  // namespace spmscan::cli
