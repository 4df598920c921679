// The tables jamvib reads back (io/tables): only the columns asked for are kept, each field
// of them parsed once; what is not a number where a number belongs, a column named twice,
// a row of the wrong length and a missing column are InputErrors naming file and line,
// word for word; numbers round-trip exactly through the writer's %.17g.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include <unistd.h>

#include "jamvib/analyzer/io/tables.hpp"

namespace {

using jamvib::CsvColumn;
using jamvib::CsvField;

// One file per process: ctest runs each test case as a process of its own, side by side.
const std::string kPath = "csv_table_test." + std::to_string(getpid()) + ".csv";

void write(const std::string& text) { std::ofstream(kPath) << text; }

jamvib::CsvTable read(const std::string& text, const std::vector<CsvColumn>& columns) {
  write(text);
  return jamvib::read_csv(kPath, columns, "a test table");
}

// The InputError of reading `text` (its what(): "file:line: message"), or "(no error)".
std::string error_of(const std::string& text, const std::vector<CsvColumn>& columns) {
  try {
    read(text, columns);
  } catch (const jamvib::InputError& error) {
    return error.what();
  }
  return "(no error)";
}

std::string at(long line, const std::string& message) { return std::string(kPath) + ":" + std::to_string(line) + ": " + message; }

class CsvRead : public ::testing::Test {
 protected:
  void TearDown() override { std::remove(kPath.c_str()); }
};

}  // namespace

// "nan" (how jamvib writes an undefined value) and an empty field are NaN; "inf" and "-inf"
// (what %.17g makes of an infinity) are infinities, which finite() refuses; rows are
// numbered by file line, blank lines counted and skipped.
TEST_F(CsvRead, NumbersUndefinedValuesAndLines) {
  const jamvib::CsvTable table =
      read("step,phi,alpha\n1,0.8,\n\n2,0.9,0.5\n3,0.95,nan\n4,-1e-05,inf\n5,.5,-inf\n6,1.,-0\n",
           {{"step", CsvField::Integer}, {"phi"}, {"alpha"}});
  ASSERT_EQ(table.size(), 6u);
  EXPECT_EQ(table.line(0), 2);
  EXPECT_EQ(table.line(1), 4);  // line 3 is blank
  EXPECT_TRUE(std::isnan(table.number(0, "alpha")));
  EXPECT_EQ(table.number(1, "alpha"), 0.5);
  EXPECT_TRUE(std::isnan(table.number(2, "alpha")));
  EXPECT_EQ(table.number(3, "alpha"), HUGE_VAL);
  EXPECT_EQ(table.number(4, "alpha"), -HUGE_VAL);
  EXPECT_TRUE(std::signbit(table.number(5, "alpha")));
  EXPECT_EQ(table.number(3, "phi"), -1e-05);
  EXPECT_EQ(table.number(4, "phi"), 0.5);
  EXPECT_EQ(table.number(5, "phi"), 1.0);
  EXPECT_EQ(table.integers("step"), (std::vector<long long>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(table.finite(1, "alpha"), 0.5);
  const auto finite_error = [&](std::size_t row) {
    try {
      table.finite(row, "alpha");
    } catch (const jamvib::InputError& error) {
      return std::string(error.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(finite_error(0), at(2, "'alpha' must be a finite number, found ''"));
  EXPECT_EQ(finite_error(2), at(5, "'alpha' must be a finite number, found 'nan'"));
  EXPECT_EQ(finite_error(3), at(6, "'alpha' must be a finite number, found 'inf'"));
  EXPECT_EQ(finite_error(4), at(7, "'alpha' must be a finite number, found '-inf'"));
}

// Exactly the decimal numbers: no sign '+', no space, no hexadecimal, no exponent without
// digits, no other spelling of infinity or NaN, nothing beyond double's range.
TEST_F(CsvRead, NotANumberIsAnErrorNamingColumnAndLine) {
  for (const char* field : {"1e", "0x10", " 1", "1 ", "+1", "0.8x", "x", "-", ".", "Inf", "infinity", "-nan", "NaN",
                            "nan(1)", "1e400", "-1e400", "1e-400", "1,5"}) {
    const std::string text = std::string("step,phi\n1,0.5\n2,") + field + "\n";
    const std::string expected = std::strchr(field, ',') ? at(3, "expected 2 fields, found 3")
                                                         : at(3, std::string("expected a number in column 'phi', found '") +
                                                                     field + "'");
    EXPECT_EQ(error_of(text, {{"phi"}}), expected) << field;
  }
  // The smallest subnormal, as %.17g writes it, is a number (std::stod refused it).
  EXPECT_EQ(read("phi\n4.9406564584124654e-324\n", {{"phi"}}).number(0, "phi"), 4.9406564584124654e-324);
}

TEST_F(CsvRead, IntegersAreDigitsWithAnOptionalMinus) {
  EXPECT_EQ(read("step\n-3\n0\n9223372036854775807\n", {{"step", CsvField::Integer}}).integers("step"),
            (std::vector<long long>{-3, 0, 9223372036854775807LL}));
  for (const char* field : {"", "+5", " 5", "5.0", "1e3", "0x10", "9223372036854775808"})
    EXPECT_EQ(error_of(std::string("step,phi\n") + field + ",0.5\n", {{"step", CsvField::Integer}}),
              at(2, std::string("expected an integer in column 'step', found '") + field + "'"))
        << field;
}

// The shape of the table: a column named twice, a row longer or shorter than the header
// (a trailing comma is one empty field more), a required column missing, a nameless one.
TEST_F(CsvRead, ShapeErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("step,phi,alpha,phi\n1,0.8,0.1,0.8\n", {{"alpha"}}),
            at(1, "the column 'phi' appears twice (columns 2 and 4): expected a test table with one column per name"));
  EXPECT_EQ(error_of("step,phi,alpha\n1,0.8,0.1\n\n2,0.8\n", {{"phi"}}), at(4, "expected 3 fields, found 2"));
  EXPECT_EQ(error_of("step,phi,alpha\n1,0.8,0.1,\n", {{"phi"}}), at(2, "expected 3 fields, found 4"));
  EXPECT_EQ(error_of("step,phi,alpha\n1,0.8,0.1,7\n", {{"phi"}}), at(2, "expected 3 fields, found 4"));
  EXPECT_EQ(error_of("step,phi\n1,0.8\n", {{"phi"}, {"alpha"}}), at(1, "no 'alpha' column (is it a test table?)"));
  EXPECT_EQ(error_of("step,,phi\n1,2,0.8\n", {{"phi"}}),
            at(1, "column 2 of the header has no name: expected a test table"));
  EXPECT_EQ(error_of("", {{"phi"}}), at(1, "empty file: expected a test table with a header row"));
  EXPECT_THROW(jamvib::read_csv("no-such-table.csv", {{"phi"}}, "a test table"), jamvib::InputError);
}

// A column not asked for is not read: junk in it is no error (the table is tidy by shape,
// checked on every row, and each reader vouches for the columns it uses). An optional
// column the table lacks is absent; asking for a column that was not read is a caller's
// bug (std::logic_error), not an input error.
TEST_F(CsvRead, ColumnsNotAskedForAreIgnored) {
  const jamvib::CsvTable table = read("step,junk,branch,phi\n1,not a number,compression,0.8\n2,,decompression,0.9\n",
                                      {{"phi"}, {"branch", CsvField::Text}, {"alpha", CsvField::Number, false}});
  EXPECT_TRUE(table.has("phi"));
  EXPECT_TRUE(table.has("branch"));
  EXPECT_FALSE(table.has("alpha"));
  EXPECT_FALSE(table.has("junk"));
  EXPECT_EQ(table.text(0, "branch"), "compression");
  EXPECT_EQ(table.text(1, "branch"), "decompression");
  EXPECT_EQ(table.numbers("phi"), (std::vector<double>{0.8, 0.9}));
  EXPECT_THROW(table.numbers("junk"), std::logic_error);
  EXPECT_THROW(table.numbers("alpha"), std::logic_error);
  EXPECT_THROW(table.numbers("branch"), std::logic_error);
  EXPECT_THROW(table.integers("phi"), std::logic_error);
}

// parse(%.17g(x)) == x for every finite double: the reader's from_chars against the
// writer's csv_number (itself byte for byte printf's %.17g) and against strtod, on random
// bit patterns (every exponent, subnormals included) and on values of the size tables hold.
TEST_F(CsvRead, NumbersRoundTripThroughPercent17g) {
  std::mt19937_64 random(20261218);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<double> values;
  while (values.size() < 100000) {
    std::uint64_t bits = random();
    double value;
    std::memcpy(&value, &bits, sizeof value);
    if (std::isfinite(value)) values.push_back(value);
    values.push_back(unit(random) * std::pow(10.0, static_cast<int>(random() % 40) - 20));
  }
  std::string text = "phi\n";
  for (double value : values) {
    const std::string written = jamvib::csv_number(value);
    char printed[32];
    std::snprintf(printed, sizeof printed, "%.17g", value);
    ASSERT_EQ(written, printed);
    text += written + "\n";
  }
  const jamvib::CsvTable table = read(text, {{"phi"}});
  ASSERT_EQ(table.size(), values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    ASSERT_EQ(std::memcmp(&table.numbers("phi")[k], &values[k], sizeof(double)), 0) << jamvib::csv_number(values[k]);
    ASSERT_EQ(table.numbers("phi")[k], std::strtod(jamvib::csv_number(values[k]).c_str(), nullptr));
  }
}

// A table's header and the units in its JSON come from one list of columns; rows have as
// many fields; an undefined value is "nan" whatever its sign bit, never an empty field.
TEST(CsvWrite, ColumnsGiveHeaderUnitsAndRows) {
  const jamvib::TableColumns columns{{"phi", "1"}, {"pressure", "pressure (LAMMPS units)"}};
  EXPECT_EQ(jamvib::csv_header(columns), "phi,pressure\n");
  const nlohmann::json units = jamvib::csv_units(columns);
  EXPECT_EQ(units.size(), 2u);
  EXPECT_EQ(units.at("pressure"), "pressure (LAMMPS units)");
  EXPECT_EQ(jamvib::csv_row(columns, {"0.5", jamvib::csv_number(std::nan(""))}), "0.5,nan\n");
  EXPECT_THROW(jamvib::csv_row(columns, {"0.5"}), std::logic_error);
  EXPECT_EQ(jamvib::csv_number(-std::nan("")), "nan");
  EXPECT_EQ(jamvib::csv_number(0.1), "0.10000000000000001");
  EXPECT_EQ(jamvib::csv_number(HUGE_VAL), "inf");
  EXPECT_EQ(jamvib::csv_number(-HUGE_VAL), "-inf");
  EXPECT_EQ(jamvib::csv_number(1e-5), "1.0000000000000001e-05");
}
