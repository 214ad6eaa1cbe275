#include "eval/sweep/csv_table.h"

#include <charconv>

#include "core/error.h"

namespace tofir::eval {

int CsvTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvLine(const CsvRecord& record) {
  std::string line;
  for (std::size_t i = 0; i < record.size(); ++i) {
    if (i) line += ',';
    line += CsvField(record[i]);
  }
  return line + "\r\n";
}

std::string CsvText(const CsvTable& table) {
  std::string text = CsvLine(table.header);
  for (const CsvRecord& row : table.rows) text += CsvLine(row);
  return text;
}

CsvTable ParseCsv(const std::string& text, const std::string& file) {
  std::vector<CsvRecord> records;
  std::vector<int> record_lines;  // where each record starts
  CsvRecord record;
  std::string field;
  bool quoted = false;
  int line = 1, quote_line = 0, record_line = 1;
  auto end_record = [&] {
    record.push_back(field);
    field.clear();
    records.push_back(std::move(record));
    record_lines.push_back(record_line);
    record.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        line += c == '\n';
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      quote_line = line;
    } else if (c == ',') {
      record.push_back(field);
      field.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      end_record();
      record_line = ++line;
    } else {
      field += c;
    }
  }
  if (quoted)
    throw core::Error(core::Location{file, quote_line, 0}, "has a quote that is not closed");
  if (!field.empty() || !record.empty()) end_record();
  if (records.empty()) throw core::Error(core::Location{file, 1, 0}, "has no header");
  CsvTable table;
  table.header = records.front();
  for (std::size_t r = 1; r < records.size(); ++r) {
    if (records[r].size() != table.header.size()) {
      throw core::Error(core::Location{file, record_lines[r], 0},
                        "has " + std::to_string(records[r].size()) + " fields, the header " +
                            std::to_string(table.header.size()));
    }
    table.rows.push_back(std::move(records[r]));
  }
  return table;
}

std::string ShortestNumber(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

}  // namespace tofir::eval
