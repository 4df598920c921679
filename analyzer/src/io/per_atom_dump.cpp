#include "jamvib/analyzer/io/per_atom_dump.hpp"

#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/mpi_gather.hpp"
#include "jamvib/analyzer/io/output.hpp"

namespace jamvib {

namespace {

// %.17g: every double round-trips. NaN of either sign is "nan" (glibc would write "-nan").
void append_real(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  char text[32];
  const int length = std::snprintf(text, sizeof text, "%.17g", value);
  out.append(text, static_cast<std::size_t>(length));
}

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

// The folder a path's files go into, when it is written without a `*` (so checkable now).
std::string folder_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

// LAMMPS's letters of the axis as the input dump had them (f, s, m kept), when they agree
// with the frame's periodicity; else pp or ff.
std::string boundary_letters(const Frame& frame, int axis) {
  const std::string& letters = frame.boundary[axis];
  const bool valid = letters.size() == 2 && letters.find_first_not_of("pfsm") == std::string::npos &&
                     (letters == "pp") == frame.box.periodic[axis] && (letters[0] == 'p') == (letters[1] == 'p');
  return valid ? letters : frame.box.periodic[axis] ? "pp" : "ff";
}

// A column's name in the style: portable gives LAMMPS's compute prefix to a name without
// one of c_ f_ v_ (ASE keeps only those).
std::string column_name(const std::string& name, DumpStyle style) {
  if (style == DumpStyle::Ovito) return name;
  for (const char* prefix : {"c_", "f_", "v_"})
    if (name.compare(0, 2, prefix) == 0) return name;
  return "c_" + name;
}

}  // namespace

std::string per_atom_dump_text(const Frame& frame, const std::vector<DumpColumn>& columns, DumpStyle style) {
  const std::size_t n = frame.size();
  if (frame.types.size() != n || frame.positions.size() != n || frame.radii.size() != n)
    throw std::invalid_argument("per_atom_dump_text: the frame's types, positions and radii are not one per atom");
  for (const DumpColumn& column : columns) {
    if (column.name.empty() || column.name.find_first_of(" \t\r\n") != std::string::npos)
      throw std::invalid_argument("per_atom_dump_text: column name '" + column.name + "' is empty or has a blank");
    if (column.values.size() != n)
      throw std::invalid_argument("per_atom_dump_text: column " + column.name + " has " +
                                  std::to_string(column.values.size()) + " values for " + std::to_string(n) + " atoms");
  }
  std::string out;
  out.reserve(256 + n * (48 + 24 * (4 + columns.size())));
  // LAMMPS puts TIME before TIMESTEP (DumpCustom::header_item); it writes %.16g there, we
  // keep all 17 digits. The portable style has none (MDAnalysis reads no TIME).
  if (style == DumpStyle::Ovito && !std::isnan(frame.time)) {
    out += "ITEM: TIME\n";
    append_real(out, frame.time);
    out += '\n';
  }
  out += "ITEM: TIMESTEP\n" + std::to_string(frame.timestep) + "\nITEM: NUMBER OF ATOMS\n" + std::to_string(n) +
         "\nITEM: BOX BOUNDS";
  for (int d = 0; d < 3; ++d) out += ' ' + boundary_letters(frame, d);
  out += '\n';
  for (int d = 0; d < 3; ++d) {
    const double lo = frame.box.lo[d], length = frame.box.length[d];
    // The dump's own upper bound when it still describes this box; lo + length otherwise.
    double hi = std::isfinite(frame.box_hi[d]) && frame.box_hi[d] - lo == length ? frame.box_hi[d] : lo + length;
    double low = lo;
    if (d == 2 && frame.dimension == 2 && !(hi > lo && std::isfinite(hi) && std::isfinite(lo))) {
      low = -0.5;  // a 2d frame built without z bounds: LAMMPS's default slab
      hi = 0.5;
    }
    append_real(out, low);
    out += ' ';
    append_real(out, hi);
    out += '\n';
  }
  out += "ITEM: ATOMS id type x y z " + column_name("radius", style);
  for (const DumpColumn& column : columns) out += ' ' + column_name(column.name, style);
  out += '\n';
  for (std::size_t i = 0; i < n; ++i) {
    out += std::to_string(static_cast<long long>(frame.ids[i]));
    out += ' ';
    out += std::to_string(frame.types[i]);
    for (int d = 0; d < 3; ++d) {
      out += ' ';
      append_real(out, frame.positions[i][d]);
    }
    out += ' ';
    append_real(out, frame.radii[i]);
    for (const DumpColumn& column : columns) {
      out += ' ';
      append_real(out, column.values[i]);
    }
    out += '\n';
  }
  return out;
}

std::string gzip_text(const std::string& text) {
  z_stream stream{};
  // 15 + 16: a gzip wrapper; zlib writes no name and a zero time into its header.
  if (deflateInit2(&stream, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("zlib: cannot start a gzip stream");
  std::string out;
  char buffer[1 << 16];
  std::size_t offset = 0;
  int status = Z_OK;
  do {
    // avail_in is 32 bits: feed at most 1 GiB at a time.
    if (stream.avail_in == 0 && offset < text.size()) {
      const std::size_t chunk = std::min<std::size_t>(text.size() - offset, std::size_t(1) << 30);
      stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data() + offset));
      stream.avail_in = static_cast<uInt>(chunk);
      offset += chunk;
    }
    stream.next_out = reinterpret_cast<Bytef*>(buffer);
    stream.avail_out = sizeof buffer;
    status = deflate(&stream, offset == text.size() ? Z_FINISH : Z_NO_FLUSH);
    if (status == Z_STREAM_ERROR) {
      deflateEnd(&stream);
      throw std::runtime_error("zlib: gzip compression failed");
    }
    out.append(buffer, sizeof buffer - stream.avail_out);
  } while (status != Z_STREAM_END);
  deflateEnd(&stream);
  return out;
}

// Rank 0's temporary of the one file, through zlib: gzip, or plain ("T": transparent).
struct PerAtomDumpWriter::Output {
  Output(const std::string& temporary, bool gzip) : path(temporary), file(gzopen(temporary.c_str(), gzip ? "wb" : "wbT")) {
    if (file) gzbuffer(file, 1 << 17);
  }
  ~Output() {
    if (file) gzclose(file);
    std::remove(path.c_str());  // a no-op once renamed into place
  }
  std::string path;
  gzFile file;
};

PerAtomDumpWriter::PerAtomDumpWriter(MPI_Comm comm, std::string path, std::vector<std::string> inputs,
                                     std::vector<std::string> other_outputs, DumpStyle style)
    : comm_(comm),
      path_(std::move(path)),
      inputs_(std::move(inputs)),
      other_outputs_(std::move(other_outputs)),
      style_(style) {
  MPI_Comm_rank(comm_, &rank_);
  per_frame_ = path_.find('*') != std::string::npos;
  gzip_ = ends_with(path_, ".gz");
  if (path_.empty() || path_.back() == '/')
    throw UsageError("refusing to write the per-atom dump '" + path_ +
                     "': give a file name (with * for one file per frame, replaced by the timestep)");
  const std::string folder = folder_of(path_);
  struct stat info{};
  if (folder.find('*') == std::string::npos && (stat(folder.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)))
    throw UsageError("cannot write the per-atom dump " + path_ + ": no folder " + folder);
  if (!per_frame_) {
    std::vector<std::string> outputs = other_outputs_;
    outputs.push_back(path_);
    check_output_paths(outputs, inputs_);
  }
  long long process = rank_ == 0 ? static_cast<long long>(getpid()) : 0;
  MPI_Bcast(&process, 1, MPI_LONG_LONG, 0, comm_);
  token_ = std::to_string(process);
}

PerAtomDumpWriter::~PerAtomDumpWriter() {
  output_.reset();
  for (const std::string& part : my_parts_) std::remove(part.c_str());
  for (const auto& staged : my_frames_) std::remove(staged.first.c_str());
}

std::string PerAtomDumpWriter::file_of(std::int64_t timestep) const {
  if (!per_frame_) return path_;
  std::string file = path_;
  file.replace(file.find('*'), 1, std::to_string(static_cast<long long>(timestep)));
  return file;
}

std::string PerAtomDumpWriter::part_of(std::size_t index) const {
  return path_ + ".part" + std::to_string(index) + ".tmp." + token_;
}

void PerAtomDumpWriter::append(const std::string& text) {
  if (!output_) {
    output_ = std::make_unique<Output>(path_ + ".tmp." + token_, gzip_);
    if (!output_->file) throw OutputError(path_, "cannot write (directory missing or not writable?)");
  }
  for (std::size_t offset = 0; offset < text.size();) {
    const unsigned chunk = static_cast<unsigned>(std::min<std::size_t>(text.size() - offset, std::size_t(1) << 30));
    if (gzwrite(output_->file, text.data() + offset, chunk) != static_cast<int>(chunk))
      throw OutputError(path_, "write failed (disk full?)");
    offset += chunk;
  }
}

void PerAtomDumpWriter::write(std::size_t index, const Frame& frame, const std::vector<DumpColumn>& columns) {
  const std::string text = per_atom_dump_text(frame, columns, style_);
  if (per_frame_) {
    const std::string file = file_of(frame.timestep);
    std::vector<std::string> outputs = other_outputs_;
    outputs.push_back(file);
    check_output_paths(outputs, inputs_);
    // Beside its place until finish(): a run that fails later leaves no frame's file.
    const std::string staged = file + ".tmp." + token_;
    write_file_atomically(staged, gzip_ ? gzip_text(text) : text);
    my_frames_.emplace_back(staged, file);
    return;
  }
  if (rank_ == 0 && index == next_) {
    append(text);
    ++next_;
    return;
  }
  // Plain text whatever the target: rank 0 compresses the whole file as one stream.
  const std::string part = part_of(index);
  my_parts_.push_back(part);
  std::ofstream out(part, std::ios::binary | std::ios::trunc);
  if (!out) throw OutputError(path_, "cannot write the part file " + part + " (directory not writable?)");
  out << text;
  out.flush();
  if (!out) throw OutputError(path_, "writing the part file " + part + " failed (disk full?)");
}

void PerAtomDumpWriter::finish(std::size_t frames) {
  if (per_frame_) {  // each rank its own frames; a failure anywhere reaches every rank
    RankFailure failure;
    failure.run([&] {
      for (const auto& [staged, file] : my_frames_)
        if (std::rename(staged.c_str(), file.c_str()) != 0)
          throw OutputError(file, "cannot rename the finished output into place");
      my_frames_.clear();
    });
    failure.agree(comm_);
    return;
  }
  // Every part is closed before rank 0 opens it.
  MPI_Barrier(comm_);
  RankFailure failure;
  if (rank_ == 0)
    failure.run([&] {
      for (std::size_t index = next_; index < frames; ++index) {
        const std::string part = part_of(index);
        std::string text;
        {
          std::ifstream in(part, std::ios::binary);
          if (!in) throw OutputError(path_, "the part file of frame " + std::to_string(index) + " is missing: " + part);
          text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
          if (in.bad()) throw OutputError(path_, "cannot read the part file " + part);
        }
        append(text);
        std::remove(part.c_str());
        ++next_;
      }
      append("");  // opens the temporary of a run without frames
      const int status = gzclose(output_->file);
      output_->file = nullptr;
      if (status != Z_OK) throw OutputError(path_, "write failed (disk full?)");
      if (std::rename(output_->path.c_str(), path_.c_str()) != 0)
        throw OutputError(path_, "cannot rename the finished output into place");
    });
  failure.agree(comm_);
  my_parts_.clear();  // rank 0 took them
}

}  // namespace jamvib
