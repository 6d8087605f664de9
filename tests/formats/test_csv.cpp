// The one CSV reader and writer (formats/csv.hpp), against RFC 4180's rules
// written out by hand in each test.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "formats/csv.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& required) {
  try {
    CsvTable::from_text(text, "f.csv", required);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Csv, FieldsHonourQuotesAndDoubledQuotes) {
  EXPECT_EQ(split_csv_record("a,\"b,c\",\"d\"\"e\","), (std::vector<std::string>{"a", "b,c", "d\"e", ""}));
  EXPECT_EQ(split_csv_record(""), (std::vector<std::string>{""}));
}

TEST(Csv, ATableIsReadByHeaderNameWhateverTheColumnOrder) {
  const CsvTable t = CsvTable::from_text("y,x\n2,1\n4,3\n", "f.csv", {"x", "y"});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.number(0, "x"), 1.0);
  EXPECT_EQ(t.number(1, "y"), 4.0);
  EXPECT_EQ(t.line(1), 3);
}

TEST(Csv, AQuotedFieldMayHoldALineBreakAndCrlfEndsRecords) {
  // Record 1 starts on line 2 and spans lines 2-3; record 2 is on line 4.
  const CsvTable t = CsvTable::from_text("id,note\r\na,\"one\ntwo\"\r\nb,\"x,y\"\r\n", "f.csv", {"id", "note"});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.text(0, "note"), "one\ntwo");
  EXPECT_EQ(t.text(1, "note"), "x,y");
  EXPECT_EQ(t.text(1, "id"), "b");
  EXPECT_EQ(t.line(0), 2);
  EXPECT_EQ(t.line(1), 4);
}

TEST(Csv, BlankLinesAreSkipped) {
  const CsvTable t = CsvTable::from_text("a\n1\n\n2\n", "f.csv", {"a"});
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.integer(1, "a"), 2);
  EXPECT_EQ(t.line(1), 4);
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(error_of("", {"a"}), "f.csv:1: missing the header line");
  EXPECT_EQ(error_of("a,b\n1,2\n", {"c"}), "f.csv:1: the header has no column 'c'");
  EXPECT_EQ(error_of("a,b\n1,2\n3\n", {"a"}), "f.csv:3: 1 fields, the header has 2");
  EXPECT_EQ(error_of("a,b\n1,\"2\n", {"a"}), "f.csv:2: unterminated quoted field");
  const CsvTable t = CsvTable::from_text("a,b\n1,x3\n", "f.csv", {"a", "b"});
  try {
    t.number(0, "b");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "f.csv:2: column 'b': 'x3' is not a number");
  }
  EXPECT_TRUE(t.flag(0, "a"));  // "1" is a flag, "2" is not
  EXPECT_THROW(CsvTable::from_text("a\n2\n", "f.csv", {"a"}).flag(0, "a"), InputError);
}

TEST(Csv, WrittenRecordsReadBackAsTheSameFields) {
  const std::vector<std::string> fields = {"plain", "with,comma", "say \"hi\"", "two\nlines", ""};
  // Quoted where needed: "with,comma" and the others in quotes, inner quotes doubled.
  EXPECT_EQ(csv_record(fields), "plain,\"with,comma\",\"say \"\"hi\"\"\",\"two\nlines\",");
  const CsvTable t = CsvTable::from_text("a,b,c,d,e\n" + csv_record(fields) + "\n", "f.csv", {"a"});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t.text(0, "b"), "with,comma");
  EXPECT_EQ(t.text(0, "c"), "say \"hi\"");
  EXPECT_EQ(t.text(0, "d"), "two\nlines");
  EXPECT_EQ(t.text(0, "e"), "");
}

}  // namespace
}  // namespace trajfuse
