// CSV text as spreadsheets and editors write it, split into rows of cells: the one tokenizer of
// every CSV file thermodem reads (a schedule stage's `file`, `thermodem branch`'s schedule,
// `thermodem cosim`'s input schedule). Header-only, so that the FMI master, which does not link
// the engine, reads its schedules the same way.
//
// What it accepts: a UTF-8 byte-order mark at the start; lines ending in \n, \r\n or \r; blank
// lines and lines of commas only (a spreadsheet's empty row); comment lines (the first character
// that is not a space or a tab is '#'); inline comments (outside double quotes, '#' ends the
// line's cells: `20, 293.15   # the turning point`); spaces and tabs around a cell; quoted cells
// (`"time [s]"`, `"a, b"`, `""` inside quotes for a quote); empty cells at the end of a line
// (the trailing commas of a row under a wider table), which are dropped. A quote that does not
// close on its line throws std::invalid_argument naming the line.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem {

struct CsvRow {
  std::size_t line = 0;  // 1-based, in the file
  std::vector<std::string> cells;
};

namespace csv_detail {

inline bool blank(char c) { return c == ' ' || c == '\t'; }

// The cells of one line (no line end in it), comments and trailing empty cells removed.
inline std::vector<std::string> cells_of(const std::string& line, std::size_t number) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false, in_quotes = false, any = false;
  auto push = [&] {
    if (!quoted) {  // unquoted: trimmed of spaces and tabs
      std::size_t a = 0, b = cell.size();
      while (a < b && blank(cell[a])) ++a;
      while (b > a && blank(cell[b - 1])) --b;
      cell = cell.substr(a, b - a);
    }
    cells.push_back(cell);
    cell.clear();
    quoted = false;
  };
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (in_quotes) {
      if (c != '"') cell += c;
      else if (k + 1 < line.size() && line[k + 1] == '"') cell += '"', ++k;
      else in_quotes = false;
      continue;
    }
    if (c == '#') break;  // a comment to the end of the line
    any = true;
    if (c == ',') {
      push();
    } else if (c == '"' && !quoted && cell.find_first_not_of(" \t") == std::string::npos) {
      cell.clear();  // the spaces before an opening quote
      quoted = in_quotes = true;
    } else if (quoted) {
      if (!blank(c))
        throw std::invalid_argument("line " + std::to_string(number) + ": text after the closing quote of a cell: `" +
                                    line + "`");
    } else {
      cell += c;
    }
  }
  if (in_quotes) throw std::invalid_argument("line " + std::to_string(number) + ": a quote that does not close: `" + line + "`");
  if (any) push();
  while (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

}  // namespace csv_detail

// The rows of CSV `text` that hold a cell (comment, blank and empty lines are no row).
inline std::vector<CsvRow> csv_rows(const std::string& text) {
  std::vector<CsvRow> rows;
  std::size_t at = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0, number = 0;
  while (at < text.size()) {
    const std::size_t end = text.find_first_of("\r\n", at);
    const std::string line = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
    ++number;
    at = end == std::string::npos ? text.size() : end + (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
    std::vector<std::string> cells = csv_detail::cells_of(line, number);
    if (!cells.empty()) rows.push_back({number, std::move(cells)});
  }
  return rows;
}

// The text of a row as read, for messages: its cells joined by commas.
inline std::string csv_row_text(const CsvRow& row) {
  std::string s;
  for (std::size_t k = 0; k < row.cells.size(); ++k) s += (k ? "," : "") + row.cells[k];
  return s;
}

}  // namespace dem
