// The dump frame parser on good and malformed text: errors name the line, never crash.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/dump/dump_frame.hpp"

using jamvib::core::DumpFormatError;
using jamvib::core::DumpFrame;
using jamvib::core::DumpFrameReader;

namespace {
const char* kHead = "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n";
const char* kBox = "ITEM: BOX BOUNDS pp pp pp\n0 10\n-5 5\n-0.5 0.5\n";

long error_line(const std::string& text) {
  std::istringstream in(text);
  DumpFrameReader reader(in);
  DumpFrame frame;
  try {
    while (reader.next(frame)) {
    }
  } catch (const DumpFormatError& error) {
    return error.line();
  }
  return 0;
}
}  // namespace

TEST(DumpFrame, ReadsScaledAndDiameterColumns) {
  std::istringstream in(std::string(kHead) + "2\n" + kBox +
                        "ITEM: ATOMS diameter xs ys type id\n2.0 0.25 0.5 1 4\n1.46 0.5 0.75 2 9\n");
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 7);
  EXPECT_EQ(frame.ids, (std::vector<std::int64_t>{4, 9}));
  EXPECT_DOUBLE_EQ(frame.positions[0][0], 2.5);
  EXPECT_DOUBLE_EQ(frame.positions[1][1], 2.5);
  EXPECT_DOUBLE_EQ(frame.radii[1], 0.73);
  EXPECT_EQ(frame.types[1], 2);
  EXPECT_FALSE(frame.has_z);
  EXPECT_FALSE(reader.next(frame));
}

// jamvib's portable per-atom dumps name the radius c_radius; radius wins when both are there.
TEST(DumpFrame, ReadsTheRadiusOfAPortableDump) {
  std::istringstream in(std::string(kHead) + "1\n" + kBox + "ITEM: ATOMS id type x y z c_radius\n3 1 1 2 0 0.73\n" +
                        "ITEM: TIMESTEP\n8\nITEM: NUMBER OF ATOMS\n1\n" + kBox +
                        "ITEM: ATOMS id type x y z c_radius radius\n3 1 1 2 0 0.73 0.5\n");
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.radii, std::vector<double>{0.73});
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.radii, std::vector<double>{0.5});
}

TEST(DumpFrame, ReadsTheTimeItem) {
  std::istringstream in(std::string("ITEM: TIME\n12.5\n") + kHead + "1\n" + kBox + "ITEM: ATOMS id x y\n3 1 2\n" +
                        "ITEM: TIMESTEP\n8\nITEM: NUMBER OF ATOMS\n1\n" + kBox + "ITEM: ATOMS id x y\n3 1 2\n");
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_DOUBLE_EQ(frame.time, 12.5);
  ASSERT_TRUE(reader.next(frame));
  EXPECT_TRUE(std::isnan(frame.time));  // this frame did not say
}

// Velocities and masses are read by name; a subnormal velocity (what viscous damping
// leaves of a rattler, written by LAMMPS as 4.9406564584124654e-324) is a number, an
// overflowing one is not.
TEST(DumpFrame, ReadsVelocitiesIncludingSubnormals) {
  std::istringstream in(std::string(kHead) + "2\n" + kBox +
                        "ITEM: ATOMS id type x y radius vx vy mass\n1 1 1 1 1 9.8813129168249309e-324 -2.5 0.5\n"
                        "2 2 3 3 0.73 0.25 4.9406564584124654e-324 0.5329\n");
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  ASSERT_EQ(frame.velocities.size(), 2u);
  EXPECT_GT(frame.velocities[0][0], 0.0);
  EXPECT_LT(frame.velocities[0][0], 1e-320);
  EXPECT_DOUBLE_EQ(frame.velocities[0][1], -2.5);
  EXPECT_DOUBLE_EQ(frame.velocities[1][0], 0.25);
  EXPECT_EQ(frame.velocities[1][2], 0.0);
  EXPECT_DOUBLE_EQ(frame.masses[1], 0.5329);
  const std::string atoms = "ITEM: ATOMS id type x y radius vx vy\n";
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + atoms + "1 1 1 1 1 1e999 0\n"), 10);
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + atoms + "1 1 1 1 1 nan 0\n"), 10);
}

TEST(DumpFrame, MalformedTextIsAnErrorAtItsLine) {
  const std::string atoms = "ITEM: ATOMS id type x y radius\n";
  EXPECT_EQ(error_line(std::string(kHead) + "4000000000000000000\n" + kBox + atoms + "1 1 1 1 1\n"), 10);  // truncated after the last line
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + atoms + "1abc 1 1 1 1\n"), 10);
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + atoms + "1 1.5 1 1 1\n"), 10);  // type must be whole
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + atoms + "1 1 0.5x 1 1\n"), 10);
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + atoms + "1 1 1 1\n"), 10);     // missing column
  EXPECT_EQ(error_line(std::string(kHead) + "-3\n"), 4);
  EXPECT_EQ(error_line(std::string(kHead) + "1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"), 5);
  EXPECT_EQ(error_line(std::string(kHead) + "1\n" + kBox + "ITEM: ATOMS type x y\n1 1 1\n"), 9);  // no id
  EXPECT_EQ(error_line("ITEM: TIMESTEP\n"), 1);
}

TEST(Contact, CoincidentCentresAreNoContact) {
  double distance = 1.0, overlap = 1.0;
  EXPECT_FALSE(jamvib::core::in_contact<2>(jamvib::core::Vector<2>(0.0, 0.0), 1.0, 1.0, 0.0, &distance, &overlap));
}

namespace {
// A one-atom frame with the given timestep and count lines, type field and box line.
std::string one_atom(const std::string& step, const std::string& count = "1", const std::string& type = "1",
                     const std::string& box_x = "0 10") {
  return "ITEM: TIMESTEP\n" + step + "\nITEM: NUMBER OF ATOMS\n" + count + "\nITEM: BOX BOUNDS pp pp pp\n" + box_x +
         "\n-5 5\n-0.5 0.5\nITEM: ATOMS id type x y z radius\n1 " + type + " 1.5 2.5 0 0.5\n";
}
std::int64_t timestep_of(const std::string& text) {
  std::istringstream in(text);
  DumpFrameReader reader(in);
  DumpFrame frame;
  reader.next(frame);
  return frame.timestep;
}
}  // namespace

// Integers are integers: no double on the way (2^53 + 1 and INT64_MAX survive), and the
// whole field must be the number ("1e3", "3.7", "12abc" and a count "1abc" are errors at
// their line, not 1, 3, 12 and 1); a type beyond int is an error, not wrapped.
TEST(DumpFrame, IntegersParsedWholeAndExactly) {
  EXPECT_EQ(timestep_of(one_atom("9007199254740993")), 9007199254740993LL);
  EXPECT_EQ(timestep_of(one_atom("9223372036854775807")), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(timestep_of(one_atom("  42 ")), 42);
  for (const char* bad : {"1e3", "3.7", "12abc", "-", "9223372036854775808"}) EXPECT_EQ(error_line(one_atom(bad)), 2) << bad;
  EXPECT_EQ(error_line(one_atom("0", "1abc")), 4);
  EXPECT_EQ(error_line(one_atom("0", "1", "4294967298")), 10);
  EXPECT_EQ(error_line(one_atom("0", "1", "0")), 10);
}

// Box bounds must be two finite numbers whose difference is finite: ±1e308 overflows the
// length (it once gave Z = 79 and Q6 = NaN).
TEST(DumpFrame, BoxBoundsAndLengthMustBeFinite) {
  EXPECT_EQ(error_line(one_atom("0", "1", "1", "-1e308 1e308")), 6);
  EXPECT_EQ(error_line(one_atom("0", "1", "1", "0 inf")), 6);
  EXPECT_EQ(error_line(one_atom("0", "1", "1", "0 10 3")), 6);
  EXPECT_EQ(error_line(one_atom("0", "1", "1", "0 10x")), 6);
  EXPECT_EQ(error_line(one_atom("0", "1", "1", "-1e307 1e307")), 0);
}

// dump_modify units yes writes ITEM: UNITS before the first frame; a z of exactly 0 (2d)
// does not count as a coordinate written with 0 significant digits.
TEST(DumpFrame, UnitsItemAndZeroZ) {
  std::istringstream in("ITEM: UNITS\nlj\nITEM: TIME\n0.5\n" + one_atom("0") + one_atom("100"));
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.time, 0.5);
  EXPECT_EQ(frame.least_digits, 2);  // 1.5 and 2.5; the z = 0 says nothing
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.timestep, 100);
  EXPECT_FALSE(reader.next(frame));
}

// A truncated last frame is an error naming its timestep.
TEST(DumpFrame, TruncatedFrameNamesItsTimestep) {
  std::istringstream in(one_atom("0") + one_atom("300", "2"));
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  try {
    reader.next(frame);
    FAIL() << "a frame of 2 atoms with 1 row must be an error";
  } catch (const DumpFormatError& error) {
    EXPECT_NE(std::string(error.what()).find("timestep 300"), std::string::npos) << error.what();
  }
}

namespace {
// The line and message of the error a text dump ends in (line 0 and "" when it reads).
struct Refusal {
  long line = 0;
  std::string message;
};
Refusal refusal(const std::string& text) {
  std::istringstream in(text);
  DumpFrameReader reader(in);
  DumpFrame frame;
  try {
    while (reader.next(frame)) {
    }
  } catch (const DumpFormatError& error) {
    return {error.line(), error.what()};
  }
  return {};
}
// One atom at timestep 0 under the given BOX BOUNDS line.
std::string with_box_line(const std::string& box_line) {
  std::string text = one_atom("0");
  const std::string standard = "ITEM: BOX BOUNDS pp pp pp\n";
  return text.replace(text.find(standard), standard.size(), box_line + "\n");
}
}  // namespace

#define EXPECT_REFUSED_AT(text, at, wanted)                                                  \
  do {                                                                                       \
    const Refusal got = refusal(text);                                                       \
    EXPECT_EQ(got.line, at) << got.message;                                                  \
    EXPECT_NE(got.message.find("line " + std::to_string(at) + ": "), std::string::npos) << got.message; \
    EXPECT_NE(got.message.find(wanted), std::string::npos) << got.message;                   \
  } while (0)

// LAMMPS refuses a negative timestep (Update::reset_timestep), so a dump never has one.
TEST(DumpStrict, NegativeTimestepIsAnError) {
  EXPECT_REFUSED_AT(one_atom("-1"), 2, "expected a timestep >= 0 (LAMMPS never writes a negative one), found -1");
  EXPECT_REFUSED_AT(one_atom("0") + one_atom("-100"), 12, "found -100");
  EXPECT_EQ(refusal(one_atom("0")).line, 0);
}

// A file's frames come in the order LAMMPS ran them, each timestep once (it refuses
// reset_timestep under an active single-file dump): a repeated or earlier timestep is an
// error at its line, naming the timestep it follows and that one's line.
TEST(DumpStrict, TimestepsIncreaseStrictlyWithinAFile) {
  EXPECT_REFUSED_AT(one_atom("100") + one_atom("100"), 12,
                    "timestep 100 follows timestep 100 (line 2): expected strictly increasing timesteps within a file");
  EXPECT_REFUSED_AT(one_atom("0") + one_atom("200") + one_atom("100"), 22, "timestep 100 follows timestep 200 (line 12)");
  // With dump_modify units yes and time yes headers the timestep lines move by one or two.
  EXPECT_REFUSED_AT("ITEM: UNITS\nlj\nITEM: TIME\n0\n" + one_atom("5") + "ITEM: TIME\n0.5\n" + one_atom("3"), 18,
                    "timestep 3 follows timestep 5 (line 6)");
  EXPECT_EQ(refusal(one_atom("0") + one_atom("1") + one_atom("9223372036854775807")).line, 0);
}

// LAMMPS writes one boundary pair per axis after BOX BOUNDS, also in 2d (z is "pp" there:
// Domain::boundary_string), separated from the item by a blank.
TEST(DumpStrict, BoxBoundsCarryExactlyThreeBoundaryPairs) {
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS"), 5, "expected three boundary pairs after 'ITEM: BOX BOUNDS'");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS  \r"), 5, "found 0 words");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS pp pp"), 5, "found 2 words");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS pp pp pp pp"), 5, "found 4 words");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDSpp pp pp"), 5,
                    "expected 'ITEM: BOX BOUNDS pp pp pp', found 'ITEM: BOX BOUNDSpp pp pp'");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS pp px pp"), 5,
                    "expected the y boundary as two of p, f, s, m (p on both sides or neither), found 'px'");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS pp pp pf"), 5, "expected the z boundary");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS PP pp pp"), 5, "found 'PP'");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS ppp pp pp"), 5, "found 'ppp'");
  EXPECT_REFUSED_AT(with_box_line("ITEM: BOX BOUNDS abc origin pp pp pp"), 5, "triclinic boxes are not supported");
  // What LAMMPS writes is read, blanks and a CRLF end aside.
  for (const char* good : {"ITEM: BOX BOUNDS pp pp pp", "ITEM: BOX BOUNDS ff sm pp", "ITEM: BOX BOUNDS\tmm fs ss\r",
                           "ITEM: BOX BOUNDS pp ff pp "}) {
    std::istringstream in(with_box_line(good));
    DumpFrameReader reader(in);
    DumpFrame frame;
    ASSERT_TRUE(reader.next(frame)) << good;
    EXPECT_EQ(frame.periodic[0], std::string(good).find("BOUNDS pp") != std::string::npos) << good;
  }
  std::istringstream in(with_box_line("ITEM: BOX BOUNDS ff sm pp"));
  DumpFrameReader reader(in);
  DumpFrame frame;
  ASSERT_TRUE(reader.next(frame));
  EXPECT_EQ(frame.boundary[0], "ff");
  EXPECT_EQ(frame.boundary[1], "sm");
  EXPECT_EQ(frame.boundary[2], "pp");
  EXPECT_EQ(frame.periodic, (std::array<bool, 3>{false, false, true}));
}

// An atom row has exactly the columns the header names: one field more (or fewer) is an
// error at its line saying how many were expected and found; trailing blanks are no field.
TEST(DumpStrict, AtomRowsHaveExactlyTheHeadersColumns) {
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n" + std::string(kBox) + "ITEM: ATOMS id type x y radius\n";
  EXPECT_REFUSED_AT(head + "1 1 1 1 0.5\n2 1 2 2 0.5 7\n", 11, "expected 5 columns, as the ATOMS header names them, found 6");
  EXPECT_REFUSED_AT(head + "1 1 1 1 0.5 7 8\n2 1 2 2 0.5\n", 10, "found 7");
  EXPECT_REFUSED_AT(head + "1 1 1 1 0.5\n2 1 2 2\n", 11, "expected 5 columns, as the ATOMS header names them, found 4");
  EXPECT_EQ(refusal(head + "1 1 1 1 0.5 \t\r\n 2 1 2 2 0.5\n").line, 0);
}

// ITEM lines are read as LAMMPS spells them: no word glued to an item, nothing after one
// that has no values on its line.
TEST(DumpStrict, ItemsAreSpelledAsLammpsWritesThem) {
  EXPECT_REFUSED_AT("ITEM: TIMESTEPS\n0\n", 1, "expected 'ITEM: TIMESTEP', found 'ITEM: TIMESTEPS'");
  EXPECT_REFUSED_AT("ITEM: TIMEX\n0.5\n" + one_atom("0"), 1, "expected 'ITEM: TIMESTEP', found 'ITEM: TIMEX'");
  EXPECT_REFUSED_AT("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMSx\n1\n", 3, "expected 'ITEM: NUMBER OF ATOMS'");
  std::string glued = one_atom("0");
  glued.replace(glued.find("ITEM: ATOMS id"), 14, "ITEM: ATOMSid");
  EXPECT_REFUSED_AT(glued, 9, "expected 'ITEM: ATOMS' and the column names, found 'ITEM: ATOMSid type x y z radius'");
  EXPECT_EQ(refusal("ITEM: TIMESTEP \r\n0\r\nITEM: NUMBER OF ATOMS\r\n1\r\nITEM: BOX BOUNDS pp pp pp\r\n0 1\r\n0 1\r\n0 1\r\n"
                    "ITEM: ATOMS id x y\r\n1 0.5 0.5\r\n")
                .line,
            0);
}
