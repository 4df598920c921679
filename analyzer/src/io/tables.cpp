#include "jamvib/analyzer/io/tables.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

namespace {

constexpr std::size_t kNoColumn = static_cast<std::size_t>(-1);

// The fields of one line: as many as its commas plus one (a line ending in a comma ends in
// an empty field).
std::size_t field_count(std::string_view line) { return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1; }

// A Number field (tables.hpp says which texts are numbers); false when it is not one.
bool parse_number(std::string_view field, double& value) {
  if (field.empty() || field == "nan") {
    value = std::nan("");
    return true;
  }
  if (field == "inf" || field == "-inf") {
    value = field[0] == '-' ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  // from_chars alone would also take "infinity", "nan(...)" and any case of them: a number
  // starts with a digit or a point, after an optional minus sign.
  const char *first = field.data(), *last = first + field.size();
  const char* start = first + (*first == '-' ? 1 : 0);
  if (start == last || !(std::isdigit(static_cast<unsigned char>(*start)) || *start == '.')) return false;
  const std::from_chars_result parsed = std::from_chars(first, last, value, std::chars_format::general);
  return parsed.ec == std::errc() && parsed.ptr == last;
}

bool parse_integer(std::string_view field, long long& value) {
  const char *first = field.data(), *last = first + field.size();
  const std::from_chars_result parsed = std::from_chars(first, last, value);
  return !field.empty() && parsed.ec == std::errc() && parsed.ptr == last;
}

}  // namespace

bool CsvTable::has(const std::string& name) const {
  for (const Column& c : columns_)
    if (c.request.name == name) return c.present;
  return false;
}

const CsvTable::Column& CsvTable::column(const std::string& name, CsvField field) const {
  for (const Column& c : columns_)
    if (c.request.name == name) {
      if (c.request.field != field) throw std::logic_error("the column '" + name + "' of " + path + " was read as another kind");
      if (!c.present) throw std::logic_error("the column '" + name + "' is not in " + path + " (ask has() first)");
      return c;
    }
  throw std::logic_error("the column '" + name + "' of " + path + " was not asked for when the table was read");
}

const std::vector<double>& CsvTable::numbers(const std::string& name) const { return column(name, CsvField::Number).numbers; }

const std::vector<long long>& CsvTable::integers(const std::string& name) const {
  return column(name, CsvField::Integer).integers;
}

const std::string& CsvTable::text(std::size_t row, const std::string& name) const {
  const Column& c = column(name, CsvField::Text);
  return c.words[c.codes[row]];
}

double CsvTable::finite(std::size_t row, const std::string& name) const {
  const Column& c = column(name, CsvField::Number);
  const double value = c.numbers[row];
  if (!std::isfinite(value)) {
    const bool empty = std::binary_search(c.empty_rows.begin(), c.empty_rows.end(), row);
    const std::string field = std::isnan(value) ? (empty ? "" : "nan") : value > 0.0 ? "inf" : "-inf";
    throw InputError(path, lines_[row], "'" + name + "' must be a finite number, found '" + field + "'");
  }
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

CsvTable read_csv(const std::string& path, const std::vector<CsvColumn>& columns, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open " + what);
  CsvTable table;
  table.path = path;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, 1, "empty file: expected " + what + " with a header row");
  std::map<std::string, std::size_t> header;
  {
    std::size_t start = 0, k = 0;
    for (std::size_t end; start <= line.size(); start = end + 1, ++k) {
      end = std::min(line.find(',', start), line.size());
      const std::string name = line.substr(start, end - start);
      if (name.empty())
        throw InputError(path, 1, "column " + std::to_string(k + 1) + " of the header has no name: expected " + what);
      const auto [at, fresh] = header.emplace(name, k);
      if (!fresh)
        throw InputError(path, 1, "the column '" + name + "' appears twice (columns " + std::to_string(at->second + 1) +
                                      " and " + std::to_string(k + 1) + "): expected " + what + " with one column per name");
    }
  }
  const std::size_t fields = header.size();
  // slot[k]: the kept column read from field k, if any.
  std::vector<std::size_t> slot(fields, kNoColumn);
  for (const CsvColumn& request : columns) {
    CsvTable::Column c;
    c.request = request;
    const auto found = header.find(request.name);
    if (found == header.end() && request.required)
      throw InputError(path, 1, "no '" + request.name + "' column (is it " + what + "?)");
    c.present = found != header.end();
    if (c.present) {
      c.position = found->second;
      if (slot[c.position] != kNoColumn) throw std::logic_error("the column '" + request.name + "' asked for twice");
      slot[c.position] = table.columns_.size();
    }
    table.columns_.push_back(std::move(c));
  }
  std::size_t last_kept = 0;
  for (std::size_t k = 0; k < fields; ++k)
    if (slot[k] != kNoColumn) last_kept = k + 1;
  std::vector<std::unordered_map<std::string, std::uint32_t>> word_codes(table.columns_.size());
  for (long number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string_view text(line);
    const std::size_t found = field_count(text);
    if (found != fields)
      throw InputError(path, number, "expected " + std::to_string(fields) + " fields, found " + std::to_string(found));
    const std::size_t row = table.lines_.size();
    std::size_t start = 0;
    for (std::size_t k = 0; k < last_kept; ++k) {
      const std::size_t end = std::min(text.find(',', start), text.size());
      const std::string_view field = text.substr(start, end - start);
      start = end + 1;
      if (slot[k] == kNoColumn) continue;
      CsvTable::Column& c = table.columns_[slot[k]];
      const auto bad = [&](const char* expected) {
        return InputError(path, number, std::string("expected ") + expected + " in column '" + c.request.name +
                                            "', found '" + std::string(field) + "'");
      };
      switch (c.request.field) {
        case CsvField::Number: {
          double value = 0.0;
          if (!parse_number(field, value)) throw bad("a number");
          if (field.empty()) c.empty_rows.push_back(row);
          c.numbers.push_back(value);
          break;
        }
        case CsvField::Integer: {
          long long value = 0;
          if (!parse_integer(field, value)) throw bad("an integer");
          c.integers.push_back(value);
          break;
        }
        case CsvField::Text: {
          auto& codes = word_codes[slot[k]];
          const auto [at, fresh] = codes.emplace(std::string(field), static_cast<std::uint32_t>(c.words.size()));
          if (fresh) c.words.push_back(at->first);
          c.codes.push_back(at->second);
          break;
        }
      }
    }
    table.lines_.push_back(number);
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
  // to_chars is printf's %.17g (C locale) by definition, without printf's cost per call.
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, value, std::chars_format::general, 17);
  return std::string(text, written.ptr);
}

}  // namespace jamvib
