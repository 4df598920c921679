#include "jamvib/analyzer/io/tables.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

double CsvTable::number(std::size_t row, const std::string& name) const {
  const std::string& field = at(row, name);
  if (field.empty() || field == "nan") return std::nan("");
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(field, &used);
  } catch (const std::logic_error&) {
    used = 0;
  }
  if (used != field.size()) throw InputError(path, lines[row], "expected a number in column '" + name + "', found '" + field + "'");
  return value;
}

double CsvTable::finite(std::size_t row, const std::string& name) const {
  const double value = number(row, name);
  if (!std::isfinite(value))
    throw InputError(path, lines[row], "'" + name + "' must be a finite number, found '" + at(row, name) + "'");
  return value;
}

nlohmann::json read_json(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open " + what);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    throw InputError(path, 0, "not JSON (expected " + what + "): " + error.what());
  }
}

CsvTable read_csv(const std::string& path, const std::vector<std::string>& required, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open " + what);
  CsvTable table;
  table.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, 1, "empty file: expected " + what + " with a header row");
  std::vector<std::string> header;
  {
    std::istringstream cells(line);
    for (std::string name; std::getline(cells, name, ',');) header.push_back(name);
  }
  for (std::size_t k = 0; k < header.size(); ++k)
    if (!table.column.emplace(header[k], k).second)
      throw InputError(path, 1, "the column '" + header[k] + "' appears twice (columns " +
                                    std::to_string(table.column[header[k]] + 1) + " and " + std::to_string(k + 1) +
                                    "): expected " + what + " with one column per name");
  for (const std::string& name : required)
    if (!table.column.count(name)) throw InputError(path, 1, "no '" + name + "' column (is it " + what + "?)");
  for (long number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::istringstream cells(line);
    for (std::string field; std::getline(cells, field, ',');) fields.push_back(field);
    if (line.back() == ',') fields.emplace_back();
    if (fields.size() != header.size())
      throw InputError(path, number, "expected " + std::to_string(header.size()) + " fields, found " + std::to_string(fields.size()));
    table.rows.push_back(std::move(fields));
    table.lines.push_back(number);
  }
  return table;
}

std::string csv_header(const TableColumns& columns) {
  std::string header;
  for (const TableColumn& column : columns) header += (header.empty() ? "" : ",") + column.name;
  return header + "\n";
}

nlohmann::json csv_units(const TableColumns& columns) {
  nlohmann::json units = nlohmann::json::object();
  for (const TableColumn& column : columns) units[column.name] = column.unit;
  return units;
}

std::string csv_row(const TableColumns& columns, const std::vector<std::string>& fields) {
  if (fields.size() != columns.size())
    throw std::logic_error("a table row of " + std::to_string(fields.size()) + " fields under a header of " +
                           std::to_string(columns.size()) + " columns");
  std::string row;
  for (std::size_t k = 0; k < fields.size(); ++k) row += (k ? "," : "") + fields[k];
  return row + "\n";
}

std::string csv_number(double value) {
  if (std::isnan(value)) return "nan";  // printf writes "-nan" for a NaN with its sign bit set
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

}  // namespace jamvib
