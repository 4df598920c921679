#pragma once
// The tables and JSON summaries jamvib writes and reads back: tidy CSV (a header row, one
// list of columns per table giving both its header and its units) and JSON files.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace jamvib {

// A tidy CSV table as jamvib writes it (header row, comma-separated, no quoting), read back
// column by column: only the columns the caller names are kept, each parsed once as the
// rows stream past (a table of 10^6 frames costs its columns' values, not its text). `what`
// names the table in errors ("a `jamvib structure` table"). InputErrors naming the file
// and line: a column named twice in the header, a required column missing, a row with
// more or fewer fields than the header, and a field of a kept column that is not of its
// kind. The columns not named are not read beyond counting their fields.
//
// The kinds of field:
//   Number   a decimal number as jamvib writes it (%.17g: "-0.10000000000000001", "1e-05",
//            also "12", ".5", "1."), "nan" or an empty field (NaN: undefined), "inf" or
//            "-inf" (what %.17g makes of an infinity; finite() refuses them). Nothing
//            else: no "+1", no " 1", no "0x10", "1e", "Inf", "infinity" or "-nan", no
//            value beyond double's range ("1e400", "1e-400"); the decimal text is
//            converted correctly rounded (std::from_chars), so parse(%.17g(x)) == x.
//   Integer  decimal digits with an optional '-' (a timestep, a count): no sign '+', no
//            space, not empty.
//   Text     any field (a word such as a branch); the distinct words are kept once.
enum class CsvField { Number, Integer, Text };

struct CsvColumn {
  std::string name;
  CsvField field = CsvField::Number;
  bool required = true;  // false: kept when the table has it (CsvTable::has), else absent
};

class CsvTable {
 public:
  std::string path;

  std::size_t size() const { return lines_.size(); }
  bool empty() const { return lines_.empty(); }
  long line(std::size_t row) const { return lines_[row]; }  // file line of a row
  // The column was asked for and the table has it.
  bool has(const std::string& name) const;
  // A Number field; NaN when undefined ("nan" or empty).
  double number(std::size_t row, const std::string& name) const { return numbers(name)[row]; }
  // The same as a finite number (a density, a fraction, a count): a missing value ("" or
  // "nan") or an infinity is an InputError at that line.
  double finite(std::size_t row, const std::string& name) const;
  long long integer(std::size_t row, const std::string& name) const { return integers(name)[row]; }
  const std::string& text(std::size_t row, const std::string& name) const;
  // A whole column, one value a row. Asking for a column that was not asked for at reading,
  // or under another kind, is a std::logic_error (a caller's bug).
  const std::vector<double>& numbers(const std::string& name) const;
  const std::vector<long long>& integers(const std::string& name) const;

 private:
  struct Column {
    CsvColumn request;
    std::size_t position = 0;  // field index in the file's rows
    bool present = false;
    std::vector<double> numbers;
    std::vector<long long> integers;
    std::vector<std::uint32_t> codes;      // Text: index into words
    std::vector<std::string> words;        // Text: the distinct words, in order of first sight
    std::vector<std::size_t> empty_rows;   // Number: rows whose field was empty (for messages)
  };
  const Column& column(const std::string& name, CsvField field) const;
  std::vector<Column> columns_;
  std::vector<long> lines_;
  friend CsvTable read_csv(const std::string& path, const std::vector<CsvColumn>& columns, const std::string& what);
};
CsvTable read_csv(const std::string& path, const std::vector<CsvColumn>& columns, const std::string& what);

// A table's columns: the header name and the unit in words ("1" for a pure number).
// Each writer keeps one list per table, from which both its CSV header and the "units"
// object of its JSON summary are made, so that the two cannot disagree.
struct TableColumn {
  std::string name;
  std::string unit;
};
using TableColumns = std::vector<TableColumn>;
std::string csv_header(const TableColumns& columns);     // "name,name,...\n"
nlohmann::json csv_units(const TableColumns& columns);   // {"name": "unit", ...}
// One row from its fields, as many as the columns (std::logic_error otherwise: a writer bug).
std::string csv_row(const TableColumns& columns, const std::vector<std::string>& fields);
// A number in a table: full precision (%.17g); an undefined value (NaN, of either sign) is
// "nan", which numpy, pandas, R and gnuplot read as NaN. No field is ever empty.
std::string csv_number(double value);

// A JSON file that jamvib wrote (`what` names it in errors: "a `jamvib jamming` summary"),
// parsed; a missing file or bad JSON is an InputError naming the file.
nlohmann::json read_json(const std::string& path, const std::string& what);

}  // namespace jamvib
