#pragma once
// One frame of a LAMMPS text dump (`dump custom` / `dump atom`), parsed from a stream the
// caller opened: timestep, box, and per-atom id and position, the columns found by name
// in the ITEM: ATOMS header (x y z, scaled xs ys zs, or unwrapped xu yu zu), and type,
// radius (or diameter), mass and velocity (vx vy [vz]) where present, and any further
// columns the caller names (e.g. a fix's per-atom values, f_ID[k]). Errors name the line
// and what was expected there. Only what LAMMPS writes is read: the ITEM lines as it spells
// them, timesteps >= 0 and strictly increasing within a file (LAMMPS refuses a negative
// timestep and a reset_timestep under an active single-file dump), one boundary pair per
// axis, and atom rows of exactly the header's columns.

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <istream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace jamvib::core {

class DumpFormatError : public std::runtime_error {
 public:
  DumpFormatError(long line, const std::string& what)
      : std::runtime_error("line " + std::to_string(line) + ": " + what), line_(line), message_(what) {}
  long line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  long line_;
  std::string message_;
};

struct DumpFrame {
  std::int64_t timestep = 0;
  // Where the timestep was read, for messages about the order of frames: its line in a text
  // dump (0 in a binary one), its byte offset in a binary dump (-1 in a text one).
  long timestep_line = 0;
  std::int64_t timestep_byte = -1;
  double time = std::nan("");          // from ITEM: TIME (dump_modify time yes), else NaN
  std::array<double, 3> lo{}, hi{};
  std::array<bool, 3> periodic{};
  // LAMMPS's boundary letters per axis, lower and upper: p (periodic), f (fixed), s (shrink-
  // wrapped), m (shrink-wrapped with a minimum).
  std::array<std::string, 3> boundary{"pp", "pp", "pp"};
  bool has_z = false;                  // a z (zs, zu) column was present
  std::vector<std::int64_t> ids;
  std::vector<std::array<double, 3>> positions;  // box coordinates (scaled ones converted)
  std::vector<int> types;              // empty without a type column
  std::vector<double> radii;           // from radius, or diameter / 2; empty without either
  std::vector<double> masses;          // empty without a mass column
  std::vector<std::array<double, 3>> velocities;  // empty without vx and vy columns
  std::vector<std::vector<double>> requested;     // the requested columns, in request order
  int least_digits = 99;               // fewest significant digits seen in a coordinate
};

// Where each quantity sits among a dump's columns (-1: absent), found by name as the
// text and the binary reader both need it: id; x y z, or scaled xs ys zs, or unwrapped
// xu yu zu; type; radius (or c_radius, as jamvib's portable per-atom dumps name it), or
// diameter; mass; vx vy [vz]; and the requested columns.
struct DumpColumnLayout {
  int id = -1, type = -1, radius = -1, diameter = -1, mass = -1;
  int axis[3] = {-1, -1, -1};
  bool scaled[3] = {false, false, false};
  int velocity[3] = {-1, -1, -1};
  bool has_velocity = false;
  std::vector<int> requested;

  // Empties the atoms of `frame` for a reader about to fill them in this layout (sized as
  // rows arrive: a count in the file is not trusted with an allocation).
  void start(DumpFrame& frame) const {
    frame.has_z = axis[2] >= 0;
    frame.requested.assign(requested.size(), {});
    frame.ids.clear();
    frame.positions.clear();
    frame.types.clear();
    frame.radii.clear();
    frame.masses.clear();
    frame.velocities.clear();
    frame.least_digits = 99;
  }

  // The layout; `missing` says what is absent ("no 'id' column", checked in that order:
  // id, x/y, the requested ones), "" when nothing is: the reader adds where it looked.
  static DumpColumnLayout of(const std::vector<std::string>& columns, const std::vector<std::string>& requested_names,
                             std::string* missing) {
    auto find = [&](std::initializer_list<std::string> names) {
      for (const auto& name : names)
        for (std::size_t c = 0; c < columns.size(); ++c)
          if (columns[c] == name) return static_cast<int>(c);
      return -1;
    };
    DumpColumnLayout layout;
    missing->clear();
    layout.id = find({"id"});
    if (layout.id < 0) {
      *missing = "no 'id' column";
      return layout;
    }
    for (int d = 0; d < 3; ++d) {
      const std::string name(1, "xyz"[d]);
      const int plain = find({name, name + "u"});
      const int reduced = find({name + "s", name + "su"});
      layout.axis[d] = plain >= 0 ? plain : reduced;
      layout.scaled[d] = plain < 0 && reduced >= 0;
    }
    if (layout.axis[0] < 0 || layout.axis[1] < 0) {
      *missing = "no x/y (xs/ys, xu/yu) columns";
      return layout;
    }
    layout.type = find({"type"});
    layout.radius = find({"radius", "c_radius"});
    layout.diameter = layout.radius < 0 ? find({"diameter"}) : -1;
    layout.mass = find({"mass"});
    for (int d = 0; d < 3; ++d) layout.velocity[d] = find({std::string("v") + "xyz"[d]});
    layout.has_velocity = layout.velocity[0] >= 0 && layout.velocity[1] >= 0;
    layout.requested.resize(requested_names.size());
    for (std::size_t r = 0; r < requested_names.size(); ++r) {
      layout.requested[r] = find({requested_names[r]});
      if (layout.requested[r] < 0) {
        *missing = "no '" + requested_names[r] + "' column";
        return layout;
      }
    }
    return layout;
  }
};

class DumpFrameReader {
 public:
  // `requested`: further columns to read by their header names (finite numbers); a frame
  // without one of them is an error.
  explicit DumpFrameReader(std::istream& in, std::vector<std::string> requested = {})
      : in_(in), requested_(std::move(requested)) {}

  // Reads the next frame; false at a clean end of the stream.
  bool next(DumpFrame& frame) {
    std::string line;
    if (!read_line(line, /*allow_eof=*/true)) return false;
    frame.time = std::nan("");
    if (is_item(line, "ITEM: UNITS")) {  // dump_modify units yes: before the first frame's header
      read_line(line);
      read_line(line);
    }
    if (is_item(line, "ITEM: TIME")) {
      frame.time = number<double>("a time");
      if (!std::isfinite(frame.time)) throw DumpFormatError(line_, "the time must be finite");
      read_line(line);
    }
    expect(line, "ITEM: TIMESTEP");
    frame.timestep = number<long long>("a timestep (an integer)");
    frame.timestep_line = line_;
    frame.timestep_byte = -1;
    if (frame.timestep < 0)
      throw DumpFormatError(line_, "expected a timestep >= 0 (LAMMPS never writes a negative one), found " +
                                       std::to_string(frame.timestep));
    // LAMMPS writes a file's frames in the order of its run, each timestep once.
    if (previous_line_ > 0 && frame.timestep <= previous_timestep_)
      throw DumpFormatError(line_, "timestep " + std::to_string(frame.timestep) + " follows timestep " +
                                       std::to_string(previous_timestep_) + " (line " + std::to_string(previous_line_) +
                                       "): expected strictly increasing timesteps within a file");
    previous_timestep_ = frame.timestep;
    previous_line_ = line_;
    read_line(line);
    expect(line, "ITEM: NUMBER OF ATOMS");
    const long long count = number<long long>("the number of atoms (an integer)");
    if (count < 0) throw DumpFormatError(line_, "negative number of atoms");
    read_line(line);
    const std::vector<std::string> words = item_words(line, "ITEM: BOX BOUNDS", "'ITEM: BOX BOUNDS pp pp pp'");
    if (!words.empty() && (words[0] == "xy" || words[0] == "abc"))
      throw DumpFormatError(line_, "triclinic boxes are not supported (orthogonal boxes only)");
    // One pair per axis, also in 2d (LAMMPS's Domain::boundary_string: z is "pp" there).
    if (words.size() != 3)
      throw DumpFormatError(line_, "expected three boundary pairs after 'ITEM: BOX BOUNDS', one per axis as LAMMPS "
                                   "writes them ('pp pp pp', also in 2d), found " +
                                       std::to_string(words.size()) + " word" + (words.size() == 1 ? "" : "s"));
    for (int d = 0; d < 3; ++d) {
      const std::string& letters = words[d];
      if (letters.size() != 2 || letters.find_first_not_of("pfsm") != std::string::npos ||
          (letters[0] == 'p') != (letters[1] == 'p'))
        throw DumpFormatError(line_, std::string("expected the ") + "xyz"[d] + " boundary as two of p, f, s, m (p on "
                                     "both sides or neither), found '" + letters + "'");
      frame.boundary[d] = letters;
      frame.periodic[d] = letters == "pp";
    }
    for (int d = 0; d < 3; ++d) {
      read_line(line);
      std::istringstream values(line);
      std::string lo, hi, extra;
      bool ok = static_cast<bool>(values >> lo >> hi) && !(values >> extra);
      if (ok) {
        try {
          frame.lo[d] = whole<double>(lo);
          frame.hi[d] = whole<double>(hi);
        } catch (const std::logic_error&) {
          ok = false;
        }
      }
      // hi - lo must be a finite length too: bounds of ±1e308 overflow it.
      if (!ok || !std::isfinite(frame.lo[d]) || !std::isfinite(frame.hi[d]) || !(frame.hi[d] > frame.lo[d]) ||
          !std::isfinite(frame.hi[d] - frame.lo[d]))
        throw DumpFormatError(line_, "expected box bounds 'lo hi': two finite numbers with hi > lo");
    }
    read_line(line);
    const std::vector<std::string> columns = item_words(line, "ITEM: ATOMS", "'ITEM: ATOMS' and the column names");
    std::string missing;
    const DumpColumnLayout layout = DumpColumnLayout::of(columns, requested_, &missing);
    if (!missing.empty()) throw DumpFormatError(line_, missing + " in the ATOMS header");
    const int id = layout.id, type = layout.type, radius = layout.radius, diameter = layout.diameter,
              mass = layout.mass;
    const int* axis = layout.axis;
    const bool* scaled = layout.scaled;
    const int* velocity = layout.velocity;
    const bool has_velocity = layout.has_velocity;
    const std::vector<int>& requested = layout.requested;
    layout.start(frame);
    // Fields are views into the reused line: no allocation per row or per field. Blanks
    // are what `istream >> string` skips (isspace in the C locale). A row has exactly the
    // header's columns: its end is checked once, after the last field.
    std::vector<std::string_view> fields(columns.size());
    for (std::int64_t k = 0; k < count; ++k) {
      if (!read_line(line, true))
        throw DumpFormatError(line_, "truncated frame at timestep " + std::to_string(frame.timestep) + ": " +
                                         std::to_string(k) + " of " + std::to_string(count) + " atoms");
      const char* cursor = line.data();
      const char* const end = cursor + line.size();
      for (auto& field : fields) {
        while (cursor != end && blank(*cursor)) ++cursor;
        if (cursor == end) throw wrong_width(line, columns.size());
        const char* start = cursor;
        while (cursor != end && !blank(*cursor)) ++cursor;
        field = std::string_view(start, static_cast<std::size_t>(cursor - start));
      }
      while (cursor != end && blank(*cursor)) ++cursor;
      if (cursor != end) throw wrong_width(line, columns.size());
      try {
        frame.ids.push_back(whole<long long>(fields[id]));
        if (frame.ids.back() < 0) throw DumpFormatError(line_, "negative atom id " + std::string(fields[id]));
        frame.positions.push_back({0.0, 0.0, 0.0});
        for (int d = 0; d < 3; ++d) {
          if (axis[d] < 0) continue;
          double value = whole<double>(fields[axis[d]]);
          if (scaled[d]) value = frame.lo[d] + value * (frame.hi[d] - frame.lo[d]);
          if (!std::isfinite(value)) throw DumpFormatError(line_, "non-finite coordinate");
          frame.positions[k][d] = value;
          // An exact 0 (z of a 2d run) says nothing about the precision the dump was written with.
          if (k < 64 && value != 0.0)
            frame.least_digits = std::min(frame.least_digits, significant_digits(fields[axis[d]]));
        }
        if (type >= 0) {
          const long long value = whole<long long>(fields[type]);
          if (value < 1 || value > std::numeric_limits<int>::max())
            throw DumpFormatError(line_, "atom type " + std::string(fields[type]) + " is not in 1.." +
                                             std::to_string(std::numeric_limits<int>::max()));
          frame.types.push_back(static_cast<int>(value));
        }
        if (radius >= 0 || diameter >= 0) {
          const double value = whole<double>(fields[radius >= 0 ? radius : diameter]) * (radius >= 0 ? 1.0 : 0.5);
          if (!(value > 0.0) || !std::isfinite(value)) throw DumpFormatError(line_, "radius must be positive and finite");
          frame.radii.push_back(value);
        }
        if (mass >= 0) {
          frame.masses.push_back(whole<double>(fields[mass]));
          if (!(frame.masses.back() > 0.0) || !std::isfinite(frame.masses.back()))
            throw DumpFormatError(line_, "mass must be positive and finite");
        }
        if (has_velocity) {
          std::array<double, 3> v{0.0, 0.0, 0.0};
          for (int d = 0; d < 3; ++d)
            if (velocity[d] >= 0) v[d] = whole<double>(fields[velocity[d]]);
          if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
            throw DumpFormatError(line_, "non-finite velocity");
          frame.velocities.push_back(v);
        }
        for (std::size_t r = 0; r < requested.size(); ++r) {
          frame.requested[r].push_back(whole<double>(fields[requested[r]]));
          if (!std::isfinite(frame.requested[r].back()))
            throw DumpFormatError(line_, "non-finite value in column '" + requested_[r] + "'");
        }
      } catch (const std::logic_error&) {
        throw DumpFormatError(line_, "expected numbers in the id, type, coordinate, radius, mass, velocity and "
                                     "requested columns");
      }
    }
    return true;
  }

 private:
  bool read_line(std::string& line, bool allow_eof = false) {
    while (std::getline(in_, line)) {
      ++line_;
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    if (allow_eof) return false;
    throw DumpFormatError(line_, "unexpected end of file");
  }
  // The line is `item` as LAMMPS spells it, with nothing after it but blanks.
  static bool is_item(const std::string& line, const std::string& item) {
    return line.compare(0, item.size(), item) == 0 && all_blank(std::string_view(line).substr(item.size()));
  }
  void expect(const std::string& line, const std::string& item) {
    if (!is_item(line, item)) throw DumpFormatError(line_, "expected '" + item + "', found " + quoted(line));
  }
  // The words after `item` on its line, which must start with it and a blank (or end there):
  // "ITEM: BOX BOUNDSpp pp pp" is no BOX BOUNDS line.
  std::vector<std::string> item_words(const std::string& line, const std::string& item, const std::string& wanted) {
    if (line.compare(0, item.size(), item) != 0 || (line.size() > item.size() && !blank(line[item.size()])))
      throw DumpFormatError(line_, "expected " + wanted + ", found " + quoted(line));
    std::istringstream rest(line.substr(item.size()));
    std::vector<std::string> words;
    for (std::string w; rest >> w;) words.push_back(w);
    return words;
  }
  // An atom row with fewer or more fields than the header names (off the hot path: counted
  // only to say so).
  DumpFormatError wrong_width(const std::string& line, std::size_t expected) const {
    std::size_t found = 0;
    for (std::size_t k = 0; k < line.size(); ++k)
      if (!blank(line[k]) && (k == 0 || blank(line[k - 1]))) ++found;
    return DumpFormatError(line_, "expected " + std::to_string(expected) + " columns, as the ATOMS header names them, "
                                  "found " + std::to_string(found));
  }
  // A line as a message shows it: on one line, quoted, its first 60 characters.
  static std::string quoted(std::string_view line) {
    std::string shown;
    for (char c : line.substr(0, 60)) shown += c >= ' ' && c != '\x7f' ? c : '?';
    return "'" + shown + (line.size() > 60 ? "...'" : "'");
  }
  static bool all_blank(std::string_view text) {
    for (char c : text)
      if (!blank(c)) return false;
    return true;
  }
  // A header value: the whole line (surrounding blanks aside) must be the number, so a
  // timestep "1e3", "3.7" or "12abc" is an error, not 1, 3 or 12.
  template <typename T>
  T number(const std::string& what) {
    std::string line;
    read_line(line);
    const auto first = line.find_first_not_of(" \t\r"), last = line.find_last_not_of(" \t\r");
    try {
      return whole<T>(line.substr(first, last - first + 1));
    } catch (const std::logic_error&) {
      throw DumpFormatError(line_, "expected " + what + ", found " + quoted(line));
    }
  }
  static bool blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n';
  }
  // The whole field must be the number: "1abc" or a type "1.5" is an error, not 1.
  // Integers are parsed as integers (std::from_chars): 2^53 + 1 keeps its last digit, and
  // anything outside long long is out of range, not wrapped.
  template <typename T>
  static T whole(std::string_view text) {
    T value{};
    if constexpr (std::is_integral_v<T>) {
      const char* begin = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
      const auto [end, status] = std::from_chars(begin, text.data() + text.size(), value);
      if (status == std::errc::result_out_of_range) throw std::out_of_range(std::string(text));
      if (status != std::errc() || end != text.data() + text.size() || begin == end)
        throw std::invalid_argument(std::string(text));
      return value;
    } else {
      static_assert(std::is_same_v<T, double>);
      // std::from_chars (correctly rounded, as glibc's strtod is) takes what a dump holds;
      // whatever it does not take whole (a leading '+', hex, a subnormal or an underflow it
      // reports as out of range, text) goes to strtod, whose rules stay the reader's.
      const auto [end, status] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (status == std::errc() && end == text.data() + text.size()) return value;
      return strtod_whole(text);
    }
  }
  // strtod, not stod: a subnormal such as 4.9e-324 (a velocity LAMMPS damped to nothing)
  // is a number; stod throws on its underflow. Overflow (±inf) is refused.
  static double strtod_whole(std::string_view field) {
    const std::string text(field);
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    const auto used = static_cast<std::size_t>(end - text.c_str());
    if (used == 0) throw std::invalid_argument(text);
    if (errno == ERANGE && std::abs(value) > 1.0) throw std::out_of_range(text);
    if (used != text.size()) throw std::invalid_argument(text);
    return value;
  }
  // Digits of the mantissa as written ("1.2345e-3" has 5; trailing zeros of an integer
  // part do not count), to warn about LAMMPS's default %g (6 digits).
  static int significant_digits(std::string_view text) {
    int digits = 0;
    bool leading = true;
    for (char c : text) {
      if (c == 'e' || c == 'E') break;
      if (c < '0' || c > '9') continue;
      if (leading && c == '0') continue;
      leading = false;
      ++digits;
    }
    return digits;
  }
  std::istream& in_;
  std::vector<std::string> requested_;
  long line_ = 0;
  // The previous frame's timestep and its line (0: no frame yet).
  std::int64_t previous_timestep_ = 0;
  long previous_line_ = 0;
};

}  // namespace jamvib::core
