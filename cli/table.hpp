// table.hpp: columns of numbers from a text file — CSV or whitespace-separated, header-tolerant.
#pragma once

#include <string>
#include <vector>

namespace spmscan::cli {

/// A table of numbers as read from a text file. Cells are numbers or empty (NaN); columns are
/// numbered from 1, as on the command line.
struct Table {
  std::string source;                        ///< the file's name as given, or "stdin"
  char separator = ',';                      ///< ',' or ';', or ' ' for runs of spaces and tabs
  std::vector<std::string> header;           ///< the cells of the last header line, empty if none
  std::vector<std::vector<double>> columns;  ///< columns[c − 1][row]; NaN for an empty cell
  std::vector<int> lines;                    ///< file line (from 1) of each row

  /// How many columns every row has.
  int width() const { return static_cast<int>(columns.size()); }
  /// How many rows of numbers were read.
  std::size_t rows() const { return lines.size(); }
  /// The column whose header cell is `name` (ASCII case ignored), 0 if none; a header is used
  /// only when it has as many cells as the rows.
  int named(const std::string& name) const;
  /// True when column c holds at least one number.
  bool numeric(int c) const;
  /// The last column holding numbers left of column `before` (1 … before − 1), 0 if none.
  int last_numeric(int before) const;
  /// The source and line of a row, e.g. "data.csv line 12".
  std::string where(std::size_t row) const;
  /// Throws UsageError unless c names a column of numbers; `option` (e.g. "--x-col") is quoted.
  void check_column(int c, const std::string& option) const;
  /// Column c at the given rows; an empty cell throws UsageError naming its line and column.
  std::vector<double> values(int c, const std::vector<std::size_t>& rows) const;
};

/// Reads `path` ("-" is stdin). Blank lines and lines starting with '#' are skipped; so are
/// header lines before the first row of numbers, which may hold no number at all. The separator
/// is that of the first line read: ';' if it has one, else ',' if it has one, else whitespace.
/// Throws UsageError — naming the line and column — for a cell that is not a finite number, a
/// row whose column count differs from the first row's, an unreadable file or one without rows.
Table read_table(const std::string& path);

/// read_table() of text already read; `source` names it in messages ("stdin", the file name).
Table parse_table(const std::string& text, const std::string& source);

}  // namespace spmscan::cli
