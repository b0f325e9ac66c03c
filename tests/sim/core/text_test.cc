#include "sim/core/text.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace gearsim {
namespace {

// RFC 4180: a field with a comma or a quote is quoted, its quotes doubled; every other field is
// written as it is; a line end becomes a space. What is written reads back field for field.
TEST(CsvTest, FreeTextIsQuotedOnlyWhereItMustBeAndReadsBack) {
  EXPECT_EQ(CsvField("timeout"), "timeout");
  EXPECT_EQ(CsvField("must be in [0, 30], got 40"), "\"must be in [0, 30], got 40\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "two lines");
  const std::vector<std::string> fields = {"3", "", "invalid", "a, b \"c\"", "locked; 54"};
  std::string line = CsvField(fields[0]);
  for (std::size_t i = 1; i < fields.size(); ++i) line.append(",").append(CsvField(fields[i]));
  EXPECT_EQ(SplitCsvRecord(line), fields) << line;
  EXPECT_EQ(SplitCsvRecord(""), std::vector<std::string>{""});
}

}  // namespace
}  // namespace gearsim
