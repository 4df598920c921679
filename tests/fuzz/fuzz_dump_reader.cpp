// libFuzzer target: the LAMMPS dump parsers (core::DumpFrameReader for text,
// core::BinaryDumpReader for input starting with the binary magic) on arbitrary bytes.
// Any input must end in frames or a DumpFormatError; anything else (a crash, an ASan or
// UBSan report, another exception, a frame that breaks the reader's own promises) is a
// finding. Built with clang by the `fuzz` preset; run by tests/fuzz/run.sh.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "jamvib/core/dump/binary_dump.hpp"
#include "jamvib/core/dump/dump_frame.hpp"

namespace {
template <typename Reader>
void check(Reader& reader) {
  jamvib::core::DumpFrame frame;
  std::int64_t previous = -1;
  try {
    for (int frames = 0; frames < 64 && reader.next(frame); ++frames) {
      // What the reader promises of every frame it returns.
      if (frame.timestep < 0 || frame.timestep <= previous) std::abort();
      previous = frame.timestep;
      for (const auto& letters : frame.boundary)
        if (letters.size() != 2 || letters.find_first_not_of("pfsm") != std::string::npos) std::abort();
      if (frame.ids.size() != frame.positions.size()) std::abort();
      if (!frame.types.empty() && frame.types.size() != frame.ids.size()) std::abort();
      if (!frame.radii.empty() && frame.radii.size() != frame.ids.size()) std::abort();
      for (int d = 0; d < 3; ++d)
        if (!(frame.hi[d] > frame.lo[d]) || !std::isfinite(frame.hi[d] - frame.lo[d])) std::abort();
      for (const auto& x : frame.positions)
        for (double v : x)
          if (!std::isfinite(v)) std::abort();
      for (double r : frame.radii)
        if (!(r > 0.0) || !std::isfinite(r)) std::abort();
      for (int t : frame.types)
        if (t < 1) std::abort();
    }
  } catch (const jamvib::core::DumpFormatError&) {
    // the expected refusal of bad input
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const char* bytes = reinterpret_cast<const char*>(data);
  std::istringstream in(std::string(bytes, size));
  if (jamvib::core::is_binary_dump(bytes, size)) {
    jamvib::core::BinaryDumpReader reader(in);
    check(reader);
  } else {
    jamvib::core::DumpFrameReader reader(in);
    check(reader);
  }
  return 0;
}
