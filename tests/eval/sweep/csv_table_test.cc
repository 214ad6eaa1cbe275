// results.csv's format (eval/sweep/csv_table.h): RFC 4180 quoting read back by Python's csv
// module (an independent reader), our reader's round trip and its errors, and numbers written
// as the shortest text that reads back exactly.
#include "eval/sweep/csv_table.h"

#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

const CsvTable& Tricky() {
  static const CsvTable table = {
      {"run", "people[0].clothing", "expect_failed"},
      {{"0", "coat", ""},
       {"1", "a,b", "say \"hi\""},
       {"2", "line\nbreak", "ttc_at_warning_s: none (no warning was raised) (expected ≥ 1.7 s)"},
       {"3", "\"", "cr\rlf\r\n"}}};
  return table;
}

TEST(CsvTable, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("x\ny"), "\"x\ny\"");
  EXPECT_EQ(CsvLine({"a", "", "b c"}), "a,,b c\r\n");
}

TEST(CsvTable, PythonsCsvModuleReadsTheFields) {
  const auto dir = testing::TempDir("csv_table");
  const std::string file = (dir / "t.csv").string();
  std::ofstream(file, std::ios::binary) << CsvText(Tricky());
  const std::string script =
      "import csv, json, sys; "
      "print(json.dumps(list(csv.reader(open(sys.argv[1], newline='', encoding='utf-8')))))";
  std::string out;
  ASSERT_EQ(testing::RunCommand(std::string(TOFIR_PYTHON) + " -c \"" + script + "\" " + file, &out),
            0)
      << out;
  const nlohmann::json rows = nlohmann::json::parse(out);
  ASSERT_EQ(rows.size(), 1 + Tricky().rows.size());
  EXPECT_EQ(rows[0].get<CsvRecord>(), Tricky().header);
  for (std::size_t r = 0; r < Tricky().rows.size(); ++r) {
    EXPECT_EQ(rows[r + 1].get<CsvRecord>(), Tricky().rows[r]) << r;
  }
}

TEST(CsvTable, ReadsBackWhatItWrites) {
  const CsvTable back = ParseCsv(CsvText(Tricky()), "t.csv");
  EXPECT_EQ(back.header, Tricky().header);
  EXPECT_EQ(back.rows, Tricky().rows);
  EXPECT_EQ(back.Column("expect_failed"), 2);
  EXPECT_EQ(back.Column("nope"), -1);
  EXPECT_EQ(ParseCsv("a,b\n1,2\n", "lf.csv").rows, (std::vector<CsvRecord>{{"1", "2"}}));
}

TEST(CsvTable, ReportsBrokenFilesWithTheirLine) {
  try {
    ParseCsv("a,b\r\n1,2\r\n\"x\ny\",2\r\n3\r\n", "short.csv");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "short.csv:5: has 1 fields, the header 2");
  }
  EXPECT_THROW(ParseCsv("a,b\r\n\"open,2\r\n", "open.csv"), core::Error);
  EXPECT_THROW(ParseCsv("", "empty.csv"), core::Error);
}

TEST(CsvTable, NumbersReadBackExactly) {
  EXPECT_EQ(ShortestNumber(3), "3");
  EXPECT_EQ(ShortestNumber(0.1), "0.1");
  EXPECT_EQ(ShortestNumber(10.8), "10.8");
  for (double v : {1.0 / 3, 2.9999999999999996, 1e-300, 123456789.125, -0.0}) {
    EXPECT_EQ(std::stod(ShortestNumber(v)), v) << ShortestNumber(v);
  }
}

}  // namespace
}  // namespace tofir::eval
