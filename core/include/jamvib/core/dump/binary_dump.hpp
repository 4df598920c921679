#pragma once
// One frame of a LAMMPS binary dump (`dump custom ... file.bin`, format revision 2 as
// LAMMPS 4Feb2025 writes it: src/dump_custom.cpp header_binary/write_binary, read back by
// tools/binary2txt.cpp), parsed from a stream the caller opened, into the same DumpFrame
// the text reader fills and with the same checks: columns are found by name in the
// header's column string, ids and types must be whole numbers, coordinates finite, radii
// and masses positive, timesteps >= 0 and strictly increasing within a file. Errors name
// the byte offset and what was expected there.
//
// Per frame: int64 -len, the magic "DUMPCUSTOM", int32 endian (1), int32 revision (2),
// int64 timestep, int64 atoms, int32 triclinic, int32 boundary[3][2] (0 p, 1 f, 2 s, 3 m),
// 6 doubles xlo xhi ylo yhi zlo zhi, int32 columns, int32 length + unit style, char time
// flag [+ double time], int32 length + column names, int32 chunks, then per chunk int32
// values and that many doubles (rows of `columns` values).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "jamvib/core/dump/dump_frame.hpp"

namespace jamvib::core {

inline constexpr char kBinaryDumpMagic[] = "DUMPCUSTOM";

// True when `head` (the first bytes of a file) starts a LAMMPS binary dump: the marker
// -10 (minus the length of the magic string) or the magic string DUMPCUSTOM after it, or
// another style's (DUMPATOM, DUMPGRID: a small negative marker and "DUMP"). One of them
// corrupt is then the binary reader's error at its byte, not a text dump's at line 1; no
// text dump starts so (it starts "ITEM: ").
inline bool is_binary_dump(const char* head, std::size_t size) {
  const std::size_t length = sizeof kBinaryDumpMagic - 1;
  if (size < sizeof(std::int64_t)) return false;
  std::int64_t marker = 0;
  std::memcpy(&marker, head, sizeof marker);
  if (marker == -static_cast<std::int64_t>(length)) return true;
  const char* magic = head + sizeof marker;
  const std::size_t after = size - sizeof marker;
  if (after >= length && std::memcmp(magic, kBinaryDumpMagic, length) == 0) return true;
  return marker < 0 && marker >= -64 && after >= 4 && std::memcmp(magic, "DUMP", 4) == 0;
}

class BinaryDumpReader {
 public:
  explicit BinaryDumpReader(std::istream& in, std::vector<std::string> requested = {})
      : in_(in), requested_(std::move(requested)) {}

  // Reads the next frame; false at a clean end of the stream.
  bool next(DumpFrame& frame) {
    std::int64_t marker = 0;
    const std::streamsize got = raw(&marker, sizeof marker);
    if (got == 0) return false;
    if (got != static_cast<std::streamsize>(sizeof marker)) truncated("the start of a frame (8 bytes)");
    const auto magic_length = static_cast<std::int64_t>(sizeof kBinaryDumpMagic - 1);
    if (marker != -magic_length) marker_error(marker, magic_length);
    char magic[sizeof kBinaryDumpMagic - 1];
    read(magic, sizeof magic, "the magic string DUMPCUSTOM");
    if (std::memcmp(magic, kBinaryDumpMagic, sizeof magic) != 0)
      fail(offset_ - static_cast<std::int64_t>(sizeof magic), "expected the magic string DUMPCUSTOM");
    const auto endian = value<std::int32_t>("the endian flag");
    if (endian != 1)
      fail(offset_ - 4, "expected the endian flag 1 (a file written on a machine of this byte order), found " +
                            std::to_string(endian));
    const auto revision = value<std::int32_t>("the format revision");
    if (revision != 2) fail(offset_ - 4, "expected format revision 2, found " + std::to_string(revision));
    frame.timestep = value<std::int64_t>("the timestep");
    frame.timestep_byte = offset_ - 8;
    frame.timestep_line = 0;
    if (frame.timestep < 0)
      fail(frame.timestep_byte, "expected a timestep >= 0 (LAMMPS never writes a negative one), found " +
                                    std::to_string(frame.timestep));
    // LAMMPS writes a file's frames in the order of its run, each timestep once.
    if (previous_byte_ >= 0 && frame.timestep <= previous_timestep_)
      fail(frame.timestep_byte, "timestep " + std::to_string(frame.timestep) + " follows timestep " +
                                    std::to_string(previous_timestep_) + " (byte " + std::to_string(previous_byte_) +
                                    "): expected strictly increasing timesteps within a file");
    previous_timestep_ = frame.timestep;
    previous_byte_ = frame.timestep_byte;
    const auto count = value<std::int64_t>("the number of atoms");
    if (count < 0) fail(offset_ - 8, "negative number of atoms");
    const auto triclinic = value<std::int32_t>("the triclinic flag");
    if (triclinic != 0) fail(offset_ - 4, "triclinic boxes are not supported (orthogonal boxes only)");
    std::int32_t boundary[6];
    read(boundary, sizeof boundary, "the boundary flags (6 ints)");
    for (int d = 0; d < 3; ++d) {
      std::string letters;
      for (int side = 0; side < 2; ++side) {
        const std::int32_t flag = boundary[2 * d + side];
        if (flag < 0 || flag > 3)
          fail(offset_ - 24, "expected boundary flags 0..3 (p, f, s, m), found " + std::to_string(flag));
        letters += "pfsm"[flag];
      }
      if ((letters[0] == 'p') != (letters[1] == 'p'))
        fail(offset_ - 24, "box boundary '" + letters + "' is not LAMMPS's (p on both sides or neither)");
      frame.boundary[d] = letters;
      frame.periodic[d] = letters == "pp";
    }
    double bounds[6];
    read(bounds, sizeof bounds, "the box bounds (6 doubles)");
    for (int d = 0; d < 3; ++d) {
      frame.lo[d] = bounds[2 * d];
      frame.hi[d] = bounds[2 * d + 1];
      if (!std::isfinite(frame.lo[d]) || !std::isfinite(frame.hi[d]) || !(frame.hi[d] > frame.lo[d]) ||
          !std::isfinite(frame.hi[d] - frame.lo[d]))
        fail(offset_ - 48, "expected box bounds 'lo hi': finite numbers with hi > lo");
    }
    const auto width = value<std::int32_t>("the number of columns");
    if (width < 1 || width > kMaxColumns)
      fail(offset_ - 4, "expected 1.." + std::to_string(kMaxColumns) + " columns, found " + std::to_string(width));
    const auto unit_length = value<std::int32_t>("the length of the unit style");
    if (unit_length < 0 || unit_length > kMaxText)
      fail(offset_ - 4, "expected a unit style of 0.." + std::to_string(kMaxText) + " characters, found " +
                            std::to_string(unit_length));
    std::string text(static_cast<std::size_t>(unit_length), '\0');
    read(text.data(), text.size(), "the unit style");
    char time_flag = 0;
    read(&time_flag, 1, "the time flag");
    frame.time = std::nan("");
    if (time_flag != 0) {
      if (time_flag != 1) fail(offset_ - 1, "expected a time flag 0 or 1, found " + std::to_string(time_flag));
      frame.time = value<double>("the time");
      if (!std::isfinite(frame.time)) fail(offset_ - 8, "the time must be finite");
    }
    const auto names_length = value<std::int32_t>("the length of the column names");
    if (names_length < 1 || names_length > kMaxText)
      fail(offset_ - 4, "expected column names of 1.." + std::to_string(kMaxText) + " characters, found " +
                            std::to_string(names_length));
    const std::int64_t names_at = offset_;
    text.assign(static_cast<std::size_t>(names_length), '\0');
    read(text.data(), text.size(), "the column names");
    std::vector<std::string> columns;
    {
      std::istringstream words(text);
      for (std::string w; words >> w;) columns.push_back(w);
    }
    if (static_cast<std::int64_t>(columns.size()) != width)
      fail(names_at, "expected " + std::to_string(width) + " column names, found " + std::to_string(columns.size()) +
                         " ('" + text + "')");
    std::string missing;
    const DumpColumnLayout layout = DumpColumnLayout::of(columns, requested_, &missing);
    if (!missing.empty()) fail(names_at, missing + " in the column names");
    const int id = layout.id, type = layout.type, radius = layout.radius, diameter = layout.diameter,
              mass = layout.mass;
    const int* axis = layout.axis;
    const bool* scaled = layout.scaled;
    const int* velocity = layout.velocity;
    const bool has_velocity = layout.has_velocity;
    const std::vector<int>& requested = layout.requested;
    const auto chunks = value<std::int32_t>("the number of chunks");
    if (chunks < 0) fail(offset_ - 4, "negative number of chunks");
    layout.start(frame);  // binary doubles carry every digit: least_digits stays 99
    const std::int64_t rows_per_block = std::max<std::int64_t>(1, kBlockValues / width);
    std::int64_t row_count = 0;
    for (std::int32_t chunk = 0; chunk < chunks; ++chunk) {
      const auto values = value<std::int32_t>("the size of chunk " + std::to_string(chunk + 1) + " of " +
                                              std::to_string(chunks));
      if (values < 0 || values % width != 0)
        fail(offset_ - 4, "expected a chunk size that is a non-negative multiple of " + std::to_string(width) +
                              " columns, found " + std::to_string(values));
      std::int64_t rows = values / width;
      if (rows > count - row_count)
        fail(offset_ - 4, "the chunks hold more than the " + std::to_string(count) + " atoms of the header");
      while (rows > 0) {
        const std::int64_t block = std::min(rows, rows_per_block);
        buffer_.resize(static_cast<std::size_t>(block * width));
        const std::int64_t at = offset_;
        const std::streamsize want = static_cast<std::streamsize>(buffer_.size() * sizeof(double));
        const std::streamsize have = raw(buffer_.data(), static_cast<std::size_t>(want));
        if (have != want)
          fail(at + have, "truncated frame at timestep " + std::to_string(frame.timestep) + ": " +
                              std::to_string(row_count + have / static_cast<std::streamsize>(width * sizeof(double))) +
                              " of " + std::to_string(count) + " atoms");
        for (std::int64_t r = 0; r < block; ++r)
          add_row(frame, &buffer_[static_cast<std::size_t>(r * width)], at + r * width * 8, id, axis, scaled, type,
                  radius, diameter, mass, velocity, has_velocity, requested);
        row_count += block;
        rows -= block;
      }
    }
    if (row_count != count)
      fail(offset_, "truncated frame at timestep " + std::to_string(frame.timestep) + ": the chunks hold " +
                        std::to_string(row_count) + " of " + std::to_string(count) + " atoms");
    frame_start_ = offset_;
    return true;
  }

 private:
  static constexpr std::int32_t kMaxColumns = 1 << 16;
  static constexpr std::int32_t kMaxText = 1 << 20;
  static constexpr std::int64_t kBlockValues = 1 << 16;

  void add_row(DumpFrame& frame, const double* row, std::int64_t at, int id, const int* axis, const bool* scaled,
               int type, int radius, int diameter, int mass, const int* velocity, bool has_velocity,
               const std::vector<int>& requested) const {
    // Ids and types are stored as doubles: whole numbers within range, nothing else.
    const double id_value = row[id];
    if (!(id_value >= 0.0 && id_value < 9.2e18 && id_value == std::floor(id_value)))
      fail(at, "expected a non-negative whole atom id, found " + show(id_value));
    frame.ids.push_back(static_cast<std::int64_t>(id_value));
    std::array<double, 3> x{0.0, 0.0, 0.0};
    for (int d = 0; d < 3; ++d) {
      if (axis[d] < 0) continue;
      double v = row[axis[d]];
      if (scaled[d]) v = frame.lo[d] + v * (frame.hi[d] - frame.lo[d]);
      if (!std::isfinite(v)) fail(at, "non-finite coordinate");
      x[d] = v;
    }
    frame.positions.push_back(x);
    if (type >= 0) {
      const double t = row[type];
      if (!(t >= 1.0 && t <= std::numeric_limits<int>::max() && t == std::floor(t)))
        fail(at, "atom type " + show(t) + " is not a whole number in 1.." + std::to_string(std::numeric_limits<int>::max()));
      frame.types.push_back(static_cast<int>(t));
    }
    if (radius >= 0 || diameter >= 0) {
      const double r = radius >= 0 ? row[radius] : row[diameter] * 0.5;
      if (!(r > 0.0) || !std::isfinite(r)) fail(at, "radius must be positive and finite");
      frame.radii.push_back(r);
    }
    if (mass >= 0) {
      if (!(row[mass] > 0.0) || !std::isfinite(row[mass])) fail(at, "mass must be positive and finite");
      frame.masses.push_back(row[mass]);
    }
    if (has_velocity) {
      std::array<double, 3> v{0.0, 0.0, 0.0};
      for (int d = 0; d < 3; ++d)
        if (velocity[d] >= 0) v[d] = row[velocity[d]];
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) fail(at, "non-finite velocity");
      frame.velocities.push_back(v);
    }
    for (std::size_t r = 0; r < requested.size(); ++r) {
      if (!std::isfinite(row[requested[r]]))
        fail(at, "non-finite value in column '" + requested_[r] + "'");
      frame.requested[r].push_back(row[requested[r]]);
    }
  }
  static std::string show(double v) {
    std::ostringstream text;
    text.precision(17);
    text << v;
    return text.str();
  }
  std::streamsize raw(void* into, std::size_t size) {
    in_.read(static_cast<char*>(into), static_cast<std::streamsize>(size));
    const std::streamsize got = in_.gcount();
    offset_ += got;
    return got;
  }
  void read(void* into, std::size_t size, const std::string& what) {
    if (raw(into, size) != static_cast<std::streamsize>(size)) truncated(what);
  }
  template <typename T>
  T value(const std::string& what) {
    T v{};
    read(&v, sizeof v, what);
    return v;
  }
  // The first 8 bytes of a frame are not -10: says what they are, and what follows them
  // when that tells the cause (a corrupt length before DUMPCUSTOM, another dump style).
  [[noreturn]] void marker_error(std::int64_t marker, std::int64_t magic_length) {
    std::string message = "expected the LAMMPS binary dump marker -" + std::to_string(magic_length) +
                          " (minus the length of the magic string DUMPCUSTOM that follows it, in a 'dump custom' "
                          ".bin file of format revision 2), found " + std::to_string(marker);
    char after[16] = {};
    const std::streamsize got = raw(after, marker < 0 && marker >= -16 ? static_cast<std::size_t>(-marker) : 10);
    const std::string magic(after, static_cast<std::size_t>(got));
    if (magic.compare(0, 10, kBinaryDumpMagic) == 0)
      message += " before the magic string DUMPCUSTOM: the length field is corrupt";
    else if (magic.compare(0, 4, "DUMP") == 0 && std::all_of(magic.begin(), magic.end(), [](char c) { return c >= 'A' && c <= 'Z'; }))
      message += " before the magic string " + magic + ": another dump style's binary file (only 'dump custom' is read)";
    fail(frame_start_, message);
  }
  [[noreturn]] void truncated(const std::string& what) const {
    fail(offset_, "truncated binary dump: expected " + what + ", found the end of the file");
  }
  // Binary files have no lines: the message names the byte offset; the line is 0.
  [[noreturn]] static void fail(std::int64_t at, const std::string& what) {
    throw DumpFormatError(0, "byte " + std::to_string(at) + ": " + what);
  }

  std::istream& in_;
  std::vector<std::string> requested_;
  std::vector<double> buffer_;
  std::int64_t offset_ = 0;
  std::int64_t frame_start_ = 0;
  // The previous frame's timestep and its byte offset (-1: no frame yet).
  std::int64_t previous_timestep_ = 0;
  std::int64_t previous_byte_ = -1;
};

}  // namespace jamvib::core
