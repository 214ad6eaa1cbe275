// CSV after RFC 4180 (`tofir sweep`'s results.csv): fields separated by commas, records ended by
// CRLF, a field quoted with "..." when it holds a comma, a quote, CR or LF, and a quote inside a
// quoted field doubled. The first record is the header.
#pragma once

#include <string>
#include <vector>

namespace tofir::eval {

using CsvRecord = std::vector<std::string>;

struct CsvTable {
  CsvRecord header;
  std::vector<CsvRecord> rows;
  // The column called `name`, or -1.
  int Column(const std::string& name) const;
};

std::string CsvField(const std::string& text);
std::string CsvLine(const CsvRecord& record);  // with the CRLF
std::string CsvText(const CsvTable& table);
// Reads what CsvText writes (and LF line ends); core::Error naming `file` and the line of a
// quote that is not closed or a record whose field count differs from the header's.
CsvTable ParseCsv(const std::string& text, const std::string& file);

// The shortest text that reads back as the same double ("0.1", "3", "1e+20"); how the sweep
// writes numbers.
std::string ShortestNumber(double value);

}  // namespace tofir::eval
