// The text reader's in-place field scan against std::strtod, bit for bit, and the binary
// dump reader (LAMMPS's `dump custom ... .bin` layout) on good, truncated and corrupt data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "jamvib/core/dump/binary_dump.hpp"
#include "jamvib/core/dump/dump_frame.hpp"

using jamvib::core::BinaryDumpReader;
using jamvib::core::DumpFormatError;
using jamvib::core::DumpFrame;
using jamvib::core::DumpFrameReader;

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Numbers as text in every shape a dump (or a hand-written file) may hold them.
std::vector<std::string> random_numbers(std::size_t count) {
  std::mt19937_64 random(20261216);
  std::vector<std::string> texts;
  char text[128];
  const char* formats[] = {"%.17g", "%.16g", "%.6g", "%.3e", "%.20e", "%a"};
  while (texts.size() < count) {
    const auto kind = random() % 8;
    double v = 0.0;
    if (kind < 4) {
      // Any finite double, from random bits: all exponents, subnormals included.
      const std::uint64_t b = random();
      std::memcpy(&v, &b, sizeof v);
      if (!std::isfinite(v)) continue;
    } else if (kind == 4) {
      // Subnormals (and the smallest normals).
      const std::uint64_t b = random() % (std::uint64_t{1} << 53);
      std::memcpy(&v, &b, sizeof v);
      if (random() % 2) v = -v;
    } else {
      // Coordinates of a box: what dumps mostly hold.
      v = std::ldexp(static_cast<double>(random() >> 11), -53) * 1000.0 - 500.0;
    }
    const char* format = formats[random() % 6];
    if (kind == 7) {
      // Up to 40 random digits with an exponent: rounding of long decimal strings, and
      // underflow past the subnormals (to zero, accepted as strtod does).
      std::string digits = random() % 2 ? "-" : (random() % 4 ? "" : "+");
      const int length = 1 + static_cast<int>(random() % 40);
      for (int k = 0; k < length; ++k) {
        digits += static_cast<char>('0' + random() % 10);
        if (k == 0) digits += '.';
      }
      digits += "e" + std::to_string(static_cast<int>(random() % 660) - 340);
      texts.push_back(digits);
      continue;
    }
    std::snprintf(text, sizeof text, format, v);
    texts.emplace_back(text);
    if (random() % 16 == 0 && texts.back()[0] != '-') texts.back().insert(0, "+");
  }
  // Overflow (%.3e of a number near DBL_MAX rounds up past it) is refused, as strtod's
  // ERANGE is: RefusesWhatStrtodRefuses covers it.
  texts.erase(std::remove_if(texts.begin(), texts.end(),
                             [](const std::string& t) {
                               errno = 0;
                               const double v = std::strtod(t.c_str(), nullptr);
                               return errno == ERANGE && std::abs(v) > 1.0;
                             }),
              texts.end());
  texts.push_back("4.9e-324");
  texts.push_back("2.4703282292062327e-324");  // rounds to the smallest subnormal
  texts.push_back("1e-400");                   // underflows to 0
  texts.push_back("2.2250738585072011e-308");
  texts.push_back("1.7976931348623157e308");
  texts.push_back("-0");
  texts.push_back("+.5");
  texts.push_back("0x1.8p1");
  return texts;
}

}  // namespace

TEST(DumpFastParse, BitIdenticalToStrtod) {
  const auto texts = random_numbers(5000);
  ASSERT_GT(texts.size(), 4900u);
  std::string dump = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(texts.size()) +
                     "\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y value\n";
  for (std::size_t k = 0; k < texts.size(); ++k)
    dump += std::to_string(k + 1) + " 0.5\t0.25  " + texts[k] + (k % 3 ? "\n" : " \r\n");
  std::istringstream in(dump);
  DumpFrameReader reader(in, {"value"});
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  ASSERT_EQ(frame.requested.at(0).size(), texts.size());
  for (std::size_t k = 0; k < texts.size(); ++k) {
    const double expected = std::strtod(texts[k].c_str(), nullptr);
    EXPECT_EQ(bits(frame.requested[0][k]), bits(expected)) << texts[k];
  }
}

TEST(DumpFastParse, RefusesWhatStrtodRefuses) {
  for (const char* bad : {"1e400", "-1e400", "1.5x", "1e", "--1", "inf", "nan", "0x", "."}) {
    const std::string dump = std::string("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n") +
                             "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y value\n1 0.5 0.5 " + bad + "\n";
    std::istringstream in(dump);
    DumpFrameReader reader(in, {"value"});
    DumpFrame frame;
    try {
      reader.next(frame);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const DumpFormatError& error) {
      EXPECT_EQ(error.line(), 10) << bad;
    }
  }
}

namespace {

// A binary dump frame as LAMMPS's DumpCustom::header_binary and write_binary write it.
struct BinaryWriter {
  std::string bytes;
  template <typename T>
  void put(T v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) {
    put<std::int32_t>(static_cast<std::int32_t>(s.size()));
    bytes += s;
  }
  void frame(std::int64_t step, const std::string& columns, const std::vector<std::vector<double>>& chunks,
             std::int64_t atoms, bool with_time = false) {
    put<std::int64_t>(-10);
    bytes += "DUMPCUSTOM";
    put<std::int32_t>(1);
    put<std::int32_t>(2);
    put<std::int64_t>(step);
    put<std::int64_t>(atoms);
    put<std::int32_t>(0);
    for (int k = 0; k < 6; ++k) put<std::int32_t>(k < 4 ? 0 : 1);
    for (double b : {0.0, 10.0, -5.0, 5.0, -0.5, 0.5}) put(b);
    std::istringstream words(columns);
    int width = 0;
    for (std::string w; words >> w;) ++width;
    put<std::int32_t>(width);
    text(step == 0 ? "lj" : "");
    put<char>(with_time ? 1 : 0);
    if (with_time) put<double>(0.25);
    text(columns);
    put<std::int32_t>(static_cast<std::int32_t>(chunks.size()));
    for (const auto& chunk : chunks) {
      put<std::int32_t>(static_cast<std::int32_t>(chunk.size()));
      for (double v : chunk) put(v);
    }
  }
};

std::string read_error(const std::string& bytes) {
  std::istringstream in(bytes);
  BinaryDumpReader reader(in);
  DumpFrame frame;
  try {
    while (reader.next(frame)) {
    }
  } catch (const DumpFormatError& error) {
    return error.message();
  }
  return "";
}

}  // namespace

TEST(BinaryDump, ReadsFramesAcrossChunks) {
  BinaryWriter file;
  file.frame(0, "id type xs ys zs diameter vx vy", {{4, 1, 0.25, 0.5, 0.5, 2.0, 1e-320, 0.5}, {}, {9, 2, 0.5, 0.75, 0.5, 1.46, 0, 0}}, 2);
  file.frame(100, "id type xs ys zs diameter vx vy", {{9, 2, 0.5, 0.75, 0.5, 1.46, 0, 0}}, 1, true);
  ASSERT_TRUE(jamvib::core::is_binary_dump(file.bytes.data(), file.bytes.size()));
  std::istringstream in(file.bytes);
  BinaryDumpReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 0);
  EXPECT_EQ(frame.ids, (std::vector<std::int64_t>{4, 9}));
  EXPECT_EQ(frame.types, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(frame.positions[0][0], 2.5);
  EXPECT_DOUBLE_EQ(frame.positions[1][1], 2.5);
  EXPECT_DOUBLE_EQ(frame.radii[1], 0.73);
  EXPECT_EQ(frame.velocities[0][0], 1e-320);
  EXPECT_TRUE(frame.has_z);
  EXPECT_EQ(frame.boundary[2], "ff");
  EXPECT_FALSE(frame.periodic[2]);
  EXPECT_TRUE(std::isnan(frame.time));
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 100);
  EXPECT_EQ(frame.time, 0.25);
  EXPECT_EQ(frame.ids, (std::vector<std::int64_t>{9}));
  EXPECT_FALSE(reader.next(frame));
}

TEST(BinaryDump, TruncatedAndCorruptFilesAreClearErrors) {
  BinaryWriter good;
  good.frame(0, "id type x y radius", {{1, 1, 0.5, 0.5, 1.0, 2, 1, 1.5, 1.5, 1.0}}, 2);
  EXPECT_EQ(read_error(good.bytes), "");
  // Cut anywhere: an error naming what was expected, never a crash or a frame.
  for (std::size_t cut = 1; cut < good.bytes.size(); ++cut) {
    const std::string message = read_error(good.bytes.substr(0, cut));
    EXPECT_NE(message.find("truncated"), std::string::npos) << cut << ": " << message;
  }
  std::string bytes = good.bytes;
  bytes[12] = 'X';
  EXPECT_NE(read_error(bytes).find("expected the magic string DUMPCUSTOM"), std::string::npos);
  bytes = good.bytes;
  bytes[22] = 3;  // revision
  EXPECT_NE(read_error(bytes).find("expected format revision 2"), std::string::npos);
  bytes = good.bytes;
  bytes[18] = 0;
  bytes[21] = 1;  // byte-swapped endian flag
  EXPECT_NE(read_error(bytes).find("endian"), std::string::npos);
  // An absurd atom count is not allocated: the chunks run out first.
  BinaryWriter huge;
  huge.frame(0, "id type x y radius", {{1, 1, 0.5, 0.5, 1.0}}, std::int64_t{1} << 60);
  EXPECT_NE(read_error(huge.bytes).find("1 of 1152921504606846976 atoms"), std::string::npos) << read_error(huge.bytes);
  // A chunk claiming 2^31 - 5 values in a short file: truncated, no allocation of its size.
  std::string claim = good.bytes.substr(0, good.bytes.size() - 84);
  const std::int32_t values = 2147483645;
  claim.append(reinterpret_cast<const char*>(&values), 4);
  claim += std::string(40, '\0');
  EXPECT_NE(read_error(claim).find("more than the 2 atoms"), std::string::npos) << read_error(claim);
  BinaryWriter fractional;
  fractional.frame(0, "id type x y radius", {{1.5, 1, 0.5, 0.5, 1.0}}, 1);
  EXPECT_NE(read_error(fractional.bytes).find("whole atom id"), std::string::npos);
  BinaryWriter no_radius_nan;
  no_radius_nan.frame(0, "id type x y radius", {{1, 1, std::nan(""), 0.5, 1.0}}, 1);
  EXPECT_NE(read_error(no_radius_nan.bytes).find("non-finite coordinate"), std::string::npos);
  BinaryWriter no_id;
  no_id.frame(0, "type x y radius", {{1, 0.5, 0.5, 1.0}}, 1);
  EXPECT_NE(read_error(no_id.bytes).find("no 'id' column"), std::string::npos);
  EXPECT_NE(read_error("ITEM: TIMESTEP\n0\n").find("expected the LAMMPS binary dump marker"), std::string::npos);
}

namespace {
// The message of the error a binary dump ends in, checked to name `at` and `wanted`.
void expect_binary_refusal(const std::string& bytes, std::int64_t at, const std::string& wanted) {
  ASSERT_TRUE(jamvib::core::is_binary_dump(bytes.data(), bytes.size())) << "read as text: " << wanted;
  const std::string message = read_error(bytes);
  EXPECT_EQ(message.rfind("byte " + std::to_string(at) + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(wanted), std::string::npos) << message;
}
}  // namespace

// A negative timestep (LAMMPS refuses one) and a repeated or earlier one within a file are
// errors at the timestep's byte (26 in a frame), naming the timestep it follows and where.
TEST(BinaryDumpStrict, TimestepsAreNonNegativeAndIncreaseStrictly) {
  const std::string columns = "id type x y radius";
  const std::vector<std::vector<double>> atom = {{1, 1, 0.5, 0.5, 1.0}};
  BinaryWriter negative;
  negative.frame(-5, columns, atom, 1);
  expect_binary_refusal(negative.bytes, 26, "expected a timestep >= 0 (LAMMPS never writes a negative one), found -5");
  BinaryWriter repeated;
  repeated.frame(100, columns, atom, 1);
  const auto second = static_cast<std::int64_t>(repeated.bytes.size());
  repeated.frame(100, columns, atom, 1);
  expect_binary_refusal(repeated.bytes, second + 26,
                        "timestep 100 follows timestep 100 (byte 26): expected strictly increasing timesteps within a file");
  BinaryWriter descending;
  descending.frame(0, columns, atom, 1);
  const auto at_200 = static_cast<std::int64_t>(descending.bytes.size());
  descending.frame(200, columns, atom, 1);
  const auto at_100 = static_cast<std::int64_t>(descending.bytes.size());
  descending.frame(100, columns, atom, 1);
  expect_binary_refusal(descending.bytes, at_100 + 26,
                        "timestep 100 follows timestep 200 (byte " + std::to_string(at_200 + 26) + ")");
  BinaryWriter increasing;
  for (std::int64_t step : {0, 1, 1000}) increasing.frame(step, columns, atom, 1);
  EXPECT_EQ(read_error(increasing.bytes), "");
}

// A corrupt length field before the magic string is the binary reader's error at byte 0
// (what was read and what was expected there), not a text dump's at line 1; so is another
// dump style's binary file (dump atom: DUMPATOM, marker -8).
TEST(BinaryDumpStrict, AWrongMagicLengthIsABinaryError) {
  BinaryWriter good;
  good.frame(0, "id type x y radius", {{1, 1, 0.5, 0.5, 1.0}}, 1);
  for (const std::int64_t marker : {std::int64_t{-11}, std::int64_t{10}, std::int64_t{0}, -(std::int64_t{1} << 40)}) {
    std::string bytes = good.bytes;
    std::memcpy(bytes.data(), &marker, sizeof marker);
    expect_binary_refusal(bytes, 0,
                          "expected the LAMMPS binary dump marker -10 (minus the length of the magic string DUMPCUSTOM "
                          "that follows it, in a 'dump custom' .bin file of format revision 2), found " +
                              std::to_string(marker) + " before the magic string DUMPCUSTOM: the length field is corrupt");
  }
  // The marker of a later frame: its byte is where that frame starts.
  std::string two = good.bytes + good.bytes;
  two[good.bytes.size()] = static_cast<char>(-12);
  expect_binary_refusal(two, static_cast<std::int64_t>(good.bytes.size()), "found -12 before the magic string DUMPCUSTOM");
  // The right marker before a wrong magic string: byte 8.
  std::string magic = good.bytes;
  magic[9] = 'A';
  expect_binary_refusal(magic, 8, "expected the magic string DUMPCUSTOM");
  // LAMMPS's dump atom binary file: its own magic string is named.
  std::string atom(8, '\0');
  const std::int64_t atom_marker = -8;
  std::memcpy(atom.data(), &atom_marker, sizeof atom_marker);
  atom += "DUMPATOM" + good.bytes.substr(18);
  expect_binary_refusal(atom, 0, "found -8 before the magic string DUMPATOM: another dump style's binary file");
  // Text is still text.
  const std::string text = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\n";
  EXPECT_FALSE(jamvib::core::is_binary_dump(text.data(), text.size()));
}
