#pragma once
// The tables and JSON summaries jamvib writes and reads back: tidy CSV (a header row, one
// list of columns per table giving both its header and its units) and JSON files.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace jamvib {

// A tidy CSV table as jamvib writes it (header row, comma-separated, no quoting), read back:
// rows of fields, each row as long as the header. `what` names the table in errors
// ("a `jamvib structure` table"); missing `required` columns and short rows are
// InputErrors naming the file and line.
struct CsvTable {
  std::string path;
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> lines;  // file line of each row
  const std::string& at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
  // The field as a number; "nan" (how jamvib writes an undefined value) and an empty field
  // are NaN; anything else not a number is an InputError at that line.
  double number(std::size_t row, const std::string& name) const;
  // The field as a finite number (a density, a fraction, a count): a missing value ("" or
  // "nan") is an InputError at that line too.
  double finite(std::size_t row, const std::string& name) const;
};
CsvTable read_csv(const std::string& path, const std::vector<std::string>& required, const std::string& what);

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
