#include "jamvib/analyzer/io/frames.hpp"

#include <glob.h>
#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <istream>
#include <streambuf>
#include <unordered_set>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/dump/binary_dump.hpp"
#include "jamvib/core/geometry/geometry.hpp"

namespace jamvib {

double Frame::packing_fraction() const {
  return core::packing_fraction(dimension, core::solid_measure(dimension, radii.data(), radii.size()), box.length);
}

namespace {

// A std::streambuf over zlib's gzFile, which reads gzip and plain files alike. A read
// error, a CRC or length mismatch, or a gzip stream cut short is remembered (zlib's own
// message) rather than taken for the end of the file; the reader checks it.
class GzipBuffer : public std::streambuf {
 public:
  explicit GzipBuffer(const std::string& path) : file_(gzopen(path.c_str(), "rb")) {
    if (file_) gzbuffer(file_, 1 << 17);
  }
  ~GzipBuffer() override {
    if (file_) gzclose(file_);
  }
  bool ok() const { return file_ != nullptr; }
  // "" while the data read so far is intact.
  const std::string& failure() const { return failure_; }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (!failure_.empty()) return traits_type::eof();
    const int count = gzread(file_, buffer_, sizeof buffer_);
    if (count <= 0) {
      int code = Z_OK;
      const char* message = gzerror(file_, &code);
      // At a clean end zlib reports Z_OK; a truncated stream is Z_BUF_ERROR, a bad CRC or
      // length Z_DATA_ERROR.
      if (count < 0 || (code != Z_OK && code != Z_STREAM_END))
        failure_ = std::string("corrupt or truncated gzip data (zlib: ") + (message ? message : "unknown error") + ")";
      return traits_type::eof();
    }
    setg(buffer_, buffer_, buffer_ + count);
    return traits_type::to_int_type(*gptr());
  }

 private:
  gzFile file_;
  std::string failure_;
  char buffer_[1 << 16];
};

std::vector<std::string> expand(const std::vector<std::string>& patterns) {
  std::vector<std::string> files;
  for (const auto& pattern : patterns) {
    // A path that exists is taken as it is, so a name such as a[1].dump is not a pattern.
    struct stat info{};
    if (stat(pattern.c_str(), &info) == 0) {
      files.push_back(pattern);
      continue;
    }
    // A folder that exists as written is taken literally, glob characters and all
    // (runs/a[1]/cycle.*.dump); only the name is then a pattern.
    std::string effective = pattern;
    const auto slash = pattern.rfind('/');
    if (slash != std::string::npos && slash > 0) {
      const std::string folder = pattern.substr(0, slash);
      struct stat folder_info{};
      if (folder.find_first_of("[]*?") != std::string::npos && stat(folder.c_str(), &folder_info) == 0 &&
          S_ISDIR(folder_info.st_mode)) {
        effective.clear();
        for (char c : folder) {
          if (c == '[' || c == ']' || c == '*' || c == '?' || c == '\\') effective += '\\';
          effective += c;
        }
        effective += pattern.substr(slash);
      }
    }
    glob_t matches{};
    const int status = glob(effective.c_str(), 0, nullptr, &matches);
    if (status == 0) {
      for (std::size_t k = 0; k < matches.gl_pathc; ++k) files.emplace_back(matches.gl_pathv[k]);
    }
    globfree(&matches);
    if (status != 0) throw InputError(pattern, 0, "no such dump file (or no file matches the pattern)");
  }
  return files;
}

// The first bytes of a file (through zlib, so a gzipped file is looked at inside); fewer
// when it is shorter.
std::string head_of(const std::string& path, std::size_t size) {
  GzipBuffer buffer(path);
  if (!buffer.ok()) throw InputError(path, 0, "cannot open");
  std::string head(size, '\0');
  head.resize(static_cast<std::size_t>(buffer.sgetn(head.data(), static_cast<std::streamsize>(size))));
  return head;
}

// A LAMMPS binary dump (`dump custom ... file.bin`) is told by its content, the magic
// string at its start, whatever its name.
bool binary_dump(const std::string& path) {
  const std::string head = head_of(path, 18);
  return core::is_binary_dump(head.data(), head.size());
}

// The next frame of a file read through `buffer`; false at its clean end. Broken gzip data
// is the error whenever there is some: the text it cut off reads as malformed, and a frame
// may end just where the data broke off. `context` prefixes format errors.
template <typename Reader>
bool next_frame(Reader& reader, const GzipBuffer& buffer, const std::string& path, const std::string& context,
                core::DumpFrame& frame) {
  bool got = false;
  try {
    got = reader.next(frame);
  } catch (const core::DumpFormatError& error) {
    if (!buffer.failure().empty()) throw InputError(path, error.line(), buffer.failure());
    throw InputError(path, error.line(), context + error.message());
  }
  if (!buffer.failure().empty()) throw InputError(path, 0, buffer.failure());
  return got;
}

}  // namespace

struct FrameStream::Open {
  Open(const std::string& path, const std::vector<std::string>& columns) : buffer(path), in(&buffer) {
    if (!buffer.ok()) throw InputError(path, 0, "cannot open");
    if (binary_dump(path))
      binary = std::make_unique<core::BinaryDumpReader>(in, columns);
    else
      text = std::make_unique<core::DumpFrameReader>(in, columns);
  }
  bool next(const std::string& path, core::DumpFrame& frame) {
    if (has_pending) {
      has_pending = false;
      frame = std::move(pending);
      return true;
    }
    return binary ? next_frame(*binary, buffer, path, "", frame) : next_frame(*text, buffer, path, "", frame);
  }
  GzipBuffer buffer;
  std::istream in;
  std::unique_ptr<core::DumpFrameReader> text;
  std::unique_ptr<core::BinaryDumpReader> binary;
  // The first frame, read to order the files, kept for next() when nothing differs
  // between that read and next()'s: a 10^6-atom text frame is then parsed once, not twice.
  core::DumpFrame pending;
  bool has_pending = false;
};

namespace {

// Where a frame's timestep was read, for messages about the order of frames: "a.dump:12"
// (a text dump's line) or "a.bin, byte 26" (a binary dump's offset).
std::string timestep_place(const std::string& file, const core::DumpFrame& frame) {
  return frame.timestep_byte >= 0 ? file + ", byte " + std::to_string(frame.timestep_byte)
                                  : file + ":" + std::to_string(frame.timestep_line);
}

// An error at a frame's timestep: the line of a text dump, the byte of a binary one.
InputError timestep_error(const std::string& file, const core::DumpFrame& frame, const std::string& what) {
  if (frame.timestep_byte >= 0)
    return InputError(file, 0, "byte " + std::to_string(frame.timestep_byte) + ": " + what);
  return InputError(file, frame.timestep_line, what);
}

// The first frame's timestep of a file (with where it was read), for the order of the
// files. A text file's first frame is read whole (a file that is no dump fails here, with
// that said); `kept` then holds the open file with that frame pending. A binary file's
// timestep sits at byte 26 (after the marker, magic, endian and revision): its frame is
// read, and checked, when its turn comes; a header that is not LAMMPS's (or too short to
// tell) is read now, for the reader's message.
core::DumpFrame first_timestep(const std::string& path, std::unique_ptr<FrameStream::Open>& kept) {
  kept = std::make_unique<FrameStream::Open>(path, std::vector<std::string>{});
  if (kept->binary) {
    const std::string head = head_of(path, 34);
    if (head.size() == 34) {
      std::int64_t marker = 0, timestep = 0;
      std::int32_t endian = 0, revision = 0;
      std::memcpy(&marker, head.data(), sizeof marker);
      std::memcpy(&endian, head.data() + 18, sizeof endian);
      std::memcpy(&revision, head.data() + 22, sizeof revision);
      std::memcpy(&timestep, head.data() + 26, sizeof timestep);
      if (marker == -10 && std::memcmp(head.data() + 8, "DUMPCUSTOM", 10) == 0 && endian == 1 && revision == 2 &&
          timestep >= 0) {
        kept.reset();
        core::DumpFrame first;
        first.timestep = timestep;
        first.timestep_byte = 26;
        return first;
      }
    }
    next_frame(*kept->binary, kept->buffer, path, "not a LAMMPS binary dump: ", kept->pending);
    throw InputError(path, 0, "not a LAMMPS binary dump: truncated header");
  }
  if (!next_frame(*kept->text, kept->buffer, path, "not a LAMMPS text dump: ", kept->pending))
    throw InputError(path, 1, "not a LAMMPS text dump: the file is empty");
  kept->has_pending = true;
  core::DumpFrame first;
  first.timestep = kept->pending.timestep;
  first.timestep_line = kept->pending.timestep_line;
  return first;
}

}  // namespace

FrameStream::FrameStream(const std::vector<std::string>& patterns, ReadOptions options) : options_(options) {
  if (options.dimension != 0 && options.dimension != 2 && options.dimension != 3)
    throw OptionError("dimension", "the dimension", "must be 2 or 3");
  files_ = expand(patterns);
  if (files_.empty()) throw UsageError("no dump files given");
  struct FirstFrame {
    std::int64_t timestep;
    std::string file;
    core::DumpFrame where;  // its timestep and where it was read, no atoms
    bool operator<(const FirstFrame& other) const {
      return timestep < other.timestep || (timestep == other.timestep && file < other.file);
    }
  };
  std::vector<FirstFrame> ordered;
  // The open first file in order, if its first frame can be kept: read without requested
  // columns it is next()'s frame only when none are requested.
  std::unique_ptr<Open> first;
  std::size_t least = 0;
  for (const auto& file : files_) {
    std::unique_ptr<Open> kept;
    core::DumpFrame where = first_timestep(file, kept);
    ordered.push_back({where.timestep, file, std::move(where)});
    if (ordered.size() == 1 || ordered.back() < ordered[least]) {
      least = ordered.size() - 1;
      first = options_.columns.empty() ? std::move(kept) : nullptr;
    }
  }
  std::stable_sort(ordered.begin(), ordered.end());
  // Frames are taken in timestep order: one timestep in two files has no place in it (next()
  // finds overlaps further in; this one is found before any frame is analysed).
  for (std::size_t k = 1; k < ordered.size(); ++k)
    if (ordered[k].timestep == ordered[k - 1].timestep)
      throw timestep_error(ordered[k].file, ordered[k].where,
                           ordered[k].file == ordered[k - 1].file
                               ? "the file is given twice (expected each frame once)"
                               : "timestep " + std::to_string(ordered[k].timestep) + " is also the first timestep of " +
                                     timestep_place(ordered[k - 1].file, ordered[k - 1].where) +
                                     ": expected distinct timesteps across files (frames are taken in timestep order)");
  files_.clear();
  for (auto& entry : ordered) files_.push_back(entry.file);
  open_ = std::move(first);
}

FrameStream::~FrameStream() = default;

bool FrameStream::next(Frame& frame) {
  core::DumpFrame raw;
  while (true) {
    if (!open_) {
      if (current_ >= files_.size()) return false;
      open_ = std::make_unique<Open>(files_[current_], options_.columns);
    }
    if (open_->next(files_[current_], raw)) break;
    open_.reset();
    ++current_;
  }
  const std::string& file = files_[current_];
  // A file's own frames increase (its reader checks); files must not overlap either.
  if (!last_place_.empty() && raw.timestep <= last_timestep_)
    throw timestep_error(file, raw,
                         "timestep " + std::to_string(raw.timestep) + " follows timestep " +
                             std::to_string(last_timestep_) + " of " + last_place_ +
                             ": expected strictly increasing timesteps across files (files are taken in the order of "
                             "their first timesteps and must not overlap)");
  last_timestep_ = raw.timestep;
  last_place_ = timestep_place(file, raw);
  if (raw.ids.empty()) throw InputError(file, 0, "frame at timestep " + std::to_string(raw.timestep) + " has no atoms");
  if (raw.radii.empty()) throw InputError(file, 0, "no 'radius' or 'diameter' column: contacts need radii");
  frame.source = file;
  frame.timestep = raw.timestep;
  frame.time = raw.time;
  frame.ids = std::move(raw.ids);
  frame.types = raw.types.empty() ? std::vector<int>(frame.ids.size(), 1) : std::move(raw.types);
  frame.positions = std::move(raw.positions);
  frame.radii = std::move(raw.radii);
  frame.masses = std::move(raw.masses);
  frame.velocities = std::move(raw.velocities);
  frame.columns = std::move(raw.requested);
  frame.least_digits = raw.least_digits;
  for (int d = 0; d < 3; ++d) {
    frame.box.lo[d] = raw.lo[d];
    frame.box.length[d] = raw.hi[d] - raw.lo[d];
    frame.box_hi[d] = raw.hi[d];
    frame.box.periodic[d] = raw.periodic[d];
    frame.boundary[d] = raw.boundary[d];
  }
  int dimension = options_.dimension;
  if (dimension == 0) {
    dimension = 2;
    if (raw.has_z)
      for (const auto& x : frame.positions)
        if (x[2] != frame.positions.front()[2]) dimension = 3;
  }
  frame.dimension = dimension;
  if (dimension_ == 0) dimension_ = dimension;
  if (dimension != dimension_)
    throw InputError(file, 0, "the frame at timestep " + std::to_string(frame.timestep) + " is " +
                                  std::to_string(dimension) + "d, earlier frames are " + std::to_string(dimension_) +
                                  "d (use --dim to force one)");
  check_frame(frame);
  if (precision_warning_.empty() && frame.least_digits <= 8)
    precision_warning_ = file + ": coordinates carry only " + std::to_string(frame.least_digits) +
                         " significant digits; overlaps of 1e-4 are then noise (use dump_modify format float %.17g)";
  return true;
}

void check_frame(const Frame& frame) {
  const std::string& file = frame.source;
  const std::size_t atoms = frame.ids.size();
  if (frame.dimension != 2 && frame.dimension != 3) throw InputError(file, 0, "the dimension must be 2 or 3");
  if (atoms == 0) throw InputError(file, 0, "frame at timestep " + std::to_string(frame.timestep) + " has no atoms");
  if (frame.types.size() != atoms || frame.positions.size() != atoms || frame.radii.size() != atoms ||
      (!frame.masses.empty() && frame.masses.size() != atoms) ||
      (!frame.velocities.empty() && frame.velocities.size() != atoms))
    throw InputError(file, 0, "ids, types, positions, radii (and masses, velocities when given) must have one entry per atom");
  for (int d = 0; d < frame.dimension; ++d)
    if (!(frame.box.length[d] > 0.0) || !std::isfinite(frame.box.length[d]) || !std::isfinite(frame.box.lo[d]))
      throw InputError(file, 0, std::string("the box along ") + "xyz"[d] + " must have a finite lower bound and a "
                                "positive finite length");
  std::unordered_set<std::int64_t> seen;
  seen.reserve(atoms);
  for (std::size_t k = 0; k < atoms; ++k) {
    const auto atom = [&] { return "atom " + std::to_string(frame.ids[k]); };  // only for a message
    if (frame.ids[k] < 0) throw InputError(file, 0, "negative atom id " + std::to_string(frame.ids[k]));
    if (!seen.insert(frame.ids[k]).second)
      throw InputError(file, 0, "atom id " + std::to_string(frame.ids[k]) + " appears twice in the frame at timestep " +
                                    std::to_string(frame.timestep));
    if (!(frame.radii[k] > 0.0) || !std::isfinite(frame.radii[k]))
      throw InputError(file, 0, atom() + ": radius must be positive and finite");
    if (!frame.masses.empty() && (!(frame.masses[k] > 0.0) || !std::isfinite(frame.masses[k])))
      throw InputError(file, 0, atom() + ": mass must be positive and finite");
    for (int d = 0; d < frame.dimension; ++d) {
      if (!std::isfinite(frame.positions[k][d])) throw InputError(file, 0, atom() + ": non-finite coordinate");
      const double s = (frame.positions[k][d] - frame.box.lo[d]) / frame.box.length[d];
      if (s < -1.0 || s > 2.0)
        throw InputError(file, 0, atom() + " lies more than a box length outside the box");
    }
    if (!frame.velocities.empty())
      for (double v : frame.velocities[k])
        if (!std::isfinite(v)) throw InputError(file, 0, atom() + ": non-finite velocity");
  }
}

void require_periodic(const Frame& frame, const std::string& analysis) {
  for (int d = 0; d < frame.dimension; ++d)
    if (!frame.box.periodic[d])
      throw InputError(frame.source, 0, "timestep " + std::to_string(frame.timestep) + ": the box is not periodic along " +
                                            std::string(1, "xyz"[d]) + " (boundary f, s or m), but " + analysis +
                                            " is defined for periodic boxes only");
}

bool find_frame(FrameStream& stream, long long step, Frame& frame) {
  while (stream.next(frame))
    if (step < 0 || frame.timestep == step) return true;
  return false;
}

}  // namespace jamvib
