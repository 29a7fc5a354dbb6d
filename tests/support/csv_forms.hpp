// The forms of one schedule CSV that spreadsheets and editors write (core/csv_text.hpp): every
// one of them holds the points (0 s, 723.15 K) and (4300 s, 293.15 K), so that each CSV reader
// of thermodem is tested on each form (tests/unit/test_input_forms.cpp, the scenario's reader;
// tests/fmi/test_fmi_input_csv.cpp, cosim's).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace dem::testing {

inline std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

// (name, text) of each form.
inline std::vector<std::pair<std::string, std::string>> schedule_csv_forms() {
  const std::string plain = "time [s],T [K]\n0,723.15\n4300,293.15\n";
  const std::string excel = "\xEF\xBB\xBF\"time [s]\",\"T [K]\",,\r\n0,723.15,,\r\n4300,293.15,,\r\n,,\r\n";
  return {
      {"plain", plain},
      {"a comment line holding a comma", "# cooled from 450 C, then held\n# t, T\n" + plain},
      {"inline comments", "time [s],T [K]   # the header, with units\n0,723.15   # the start, hot\n"
                          "4300,293.15 # the turning point, 20 C\n"},
      {"blank and white lines", "\ntime [s],T [K]\n\n  \t\n0,723.15\n\n4300,293.15\n\n\n"},
      {"CRLF line ends", replace_all(plain, "\n", "\r\n")},
      {"CR line ends", replace_all(plain, "\n", "\r")},
      {"no line end at the end", "time [s],T [K]\n0,723.15\n4300,293.15"},
      {"a UTF-8 byte-order mark", "\xEF\xBB\xBF" + plain},
      {"quoted headers and cells", "\"time [s]\", \"T [K]\"\n\"0\",\"723.15\"\n4300,\"293.15\"\n"},
      {"trailing commas", "time [s],T [K],\n0,723.15,,\n4300,293.15,\n"},
      {"whitespace around the cells", "  time [s] ,\tT [K]\t\n 0 ,\t723.15 \t\n4300 , 293.15   \n"},
      {"rows of commas only", "time [s],T [K]\n,\n0,723.15\n,,,\n4300,293.15\n"},
      {"a spreadsheet's CSV export (BOM, quotes, CRLF, trailing commas, an empty row)", excel},
  };
}

}  // namespace dem::testing
