#include "jamvib/analyzer/io/checkpoint.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/output.hpp"

namespace jamvib {

namespace fs = std::filesystem;

namespace {

class Fnv1a {
 public:
  template <typename T>
  void add(const T& value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    add_bytes(bytes, sizeof(T));
  }
  void add_bytes(const unsigned char* bytes, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k) hash_ = (hash_ ^ bytes[k]) * 1099511628211ull;
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

std::string read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "cannot be read");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string frame_file(const std::string& folder, std::size_t index) {
  return folder + "/frame." + std::to_string(index) + ".cbor";
}

std::uint64_t digest_of(const unsigned char* bytes, std::size_t count) {
  Fnv1a hash;
  hash.add_bytes(bytes, count);
  return hash.value();
}
std::uint64_t digest_of(const std::vector<std::uint8_t>& bytes) { return digest_of(bytes.data(), bytes.size()); }
std::uint64_t digest_of(const std::string& text) {
  return digest_of(reinterpret_cast<const unsigned char*>(text.data()), text.size());
}

// A frame file: {"record": the record's CBOR bytes, "digest": their FNV-1a}, the record
// carrying the digest of the run's description. The record of a file that was damaged
// (the digest of its bytes differs) or made by another run (another description's digest)
// is not returned: the frame is analysed again.
std::string frame_file_bytes(const nlohmann::json& record) {
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(record);
  const nlohmann::json file = {{"record", nlohmann::json::binary(bytes)}, {"digest", digest_of(bytes)}};
  const std::vector<std::uint8_t> out = nlohmann::json::to_cbor(file);
  return std::string(out.begin(), out.end());
}
// The record of a frame file, or the reason it is not taken.
nlohmann::json record_of(const std::string& bytes, std::uint64_t run_digest, std::string& why) {
  const nlohmann::json file = nlohmann::json::from_cbor(bytes);
  if (!file.is_object() || !file.contains("record") || !file["record"].is_binary() || !file.contains("digest") ||
      !file["digest"].is_number_unsigned()) {
    why = "not a frame file of this version";
    return nullptr;
  }
  const std::vector<std::uint8_t>& record_bytes = file["record"].get_binary();
  if (digest_of(record_bytes) != file["digest"].get<std::uint64_t>()) {
    why = "its content does not match its digest (the file was changed or damaged)";
    return nullptr;
  }
  nlohmann::json record = nlohmann::json::from_cbor(record_bytes);
  if (!record.is_object() || !record.contains("run") || record["run"] != run_digest) {
    why = "it was made by a run with another description (options, inputs or versions)";
    return nullptr;
  }
  return record;
}

// A frame's own file staged for the output OUTPUT: OUTPUT.<...>.csv (not run.json or a
// frame record, whatever the output is called).
bool is_staged(const std::string& name, const std::string& output) {
  const std::string prefix = fs::path(output).filename().string() + ".";
  return name.rfind(prefix, 0) == 0 && name.size() > prefix.size() + 4 && name.compare(name.size() - 4, 4, ".csv") == 0 &&
         name.find(".tmp.") == std::string::npos;
}

// Whether `folder` holds only what a checkpoint is made of (run.json, frame.N.cbor, the
// staged per-frame files OUTPUT.*.csv, and the temporary files of their atomic writes,
// NAME.tmp.PID): jamvib removes no other.
bool made_by_jamvib(const std::string& folder, const std::string& output, std::string& stranger) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(folder, error);
  if (!fs::is_directory(status)) {
    stranger = fs::is_symlink(status) ? "a symbolic link" : "not a folder";
    return false;
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    const std::string stem = name.substr(0, name.find(".tmp."));
    const bool frame = stem.rfind("frame.", 0) == 0 && stem.size() > 11 &&
                       stem.compare(stem.size() - 5, 5, ".cbor") == 0 &&
                       stem.find_first_not_of("0123456789", 6) == stem.size() - 5;
    if (!entry.is_regular_file(error) || (stem != "run.json" && !frame && !is_staged(stem, output))) {
      stranger = "it holds " + name + ", which no checkpoint holds";
      return false;
    }
  }
  return !error;
}

// The first place two runs' descriptions differ, as "key: earlier vs now".
std::string first_difference(const nlohmann::json& earlier, const nlohmann::json& now) {
  const nlohmann::json patch = nlohmann::json::diff(earlier, now);
  if (patch.empty()) return {};
  const nlohmann::json::json_pointer where(patch[0]["path"].get<std::string>());
  const std::string before = earlier.contains(where) ? earlier[where].dump() : "(absent)";
  const std::string after = now.contains(where) ? now[where].dump() : "(absent)";
  return where.to_string() + ": " + before + " then, " + after + " now";
}

void broadcast_bytes(MPI_Comm comm, std::string& bytes) {
  unsigned long long length = bytes.size();
  MPI_Bcast(&length, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  bytes.resize(length);
  // In pieces below INT_MAX bytes.
  constexpr unsigned long long kPiece = 1ull << 30;
  for (unsigned long long offset = 0; offset < length; offset += kPiece)
    MPI_Bcast(bytes.data() + offset, static_cast<int>(std::min(kPiece, length - offset)), MPI_CHAR, 0, comm);
}

}  // namespace

std::uint64_t frame_fingerprint(const Frame& frame) {
  Fnv1a hash;
  hash.add(frame.timestep);
  hash.add(frame.dimension);
  hash.add(static_cast<std::uint64_t>(frame.size()));
  for (int a = 0; a < 3; ++a) {
    hash.add(frame.box.lo[a]);
    hash.add(frame.box.length[a]);
  }
  for (std::size_t i = 0; i < frame.size(); ++i) {
    hash.add(frame.ids[i]);
    hash.add(frame.types[i]);
    for (int a = 0; a < frame.dimension; ++a) hash.add(frame.positions[i][a]);
    hash.add(frame.radii.empty() ? 0.0 : frame.radii[i]);
  }
  return hash.value();
}

FrameCheckpoint::FrameCheckpoint(MPI_Comm comm, const std::string& output, nlohmann::json run, bool resume)
    : output_(output), folder_(output + ".checkpoint"), run_(run.dump(2) + "\n"), run_digest_(digest_of(run_)) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  // Rank 0 reads or begins the checkpoint; every rank learns the outcome and the records.
  std::string problem, packed;
  if (rank == 0) {
    try {
      const std::string run_file = folder_ + "/run.json";
      nlohmann::json records = nlohmann::json::array();
      std::error_code exists_error;
      std::string stranger;
      if (fs::exists(fs::symlink_status(folder_, exists_error)) && !made_by_jamvib(folder_, output_, stranger))
        throw UsageError(folder_ + " is in the way of this run's checkpoint but is not one jamvib made (" + stranger +
                         "): move it away or choose another output; jamvib removes nothing it did not write");
      const bool earlier = resume && fs::exists(run_file, exists_error);
      if (earlier) {
        nlohmann::json before;
        try {
          before = nlohmann::json::parse(read_whole(run_file));
        } catch (const nlohmann::json::exception&) {
          throw UsageError(run_file + ": the checkpoint's description is not JSON; remove " + folder_ +
                           " (or run without --resume) to start afresh");
        }
        const std::string difference = first_difference(before, run);
        if (!difference.empty())
          throw UsageError("--resume: the checkpoint " + folder_ + " was made by a different run (" + difference +
                           "); run without --resume to start afresh, or repeat the earlier run's options");
        for (const fs::directory_entry& entry : fs::directory_iterator(folder_)) {
          const std::string name = entry.path().filename().string();
          if (name.rfind("frame.", 0) != 0 || entry.path().extension() != ".cbor") continue;
          std::string why;
          try {
            nlohmann::json record = record_of(read_whole(entry.path()), run_digest_, why);
            if (!record.is_null()) records.push_back(std::move(record));
          } catch (const std::exception& error) {
            why = std::string("it cannot be read: ") + error.what();
          }
          if (!why.empty())
            std::cerr << "jamvib: warning: " << entry.path().string() << " is not used (" << why
                      << "); its frame is analysed again\n";
        }
      } else {
        // Begun afresh: the folder appears with the first frame saved or file staged, so a run
        // that fails before any frame is finished leaves nothing behind.
        std::error_code ignored;
        fs::remove_all(folder_, ignored);
      }
      const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(records);
      packed.assign(bytes.begin(), bytes.end());
    } catch (const std::exception& error) {
      problem = error.what();
      if (problem.empty()) problem = "the checkpoint failed";
    }
  }
  broadcast_bytes(comm, problem);
  if (!problem.empty()) throw UsageError(problem);
  broadcast_bytes(comm, packed);
  const nlohmann::json records = nlohmann::json::from_cbor(packed);
  // A record not of the shape save() writes is left out, so its frame is analysed again.
  for (const nlohmann::json& entry : records) {
    if (!entry.is_object() || !entry.contains("index") || !entry["index"].is_number_unsigned() ||
        !entry.contains("timestep") || !entry["timestep"].is_number_integer() || !entry.contains("fingerprint") ||
        !entry["fingerprint"].is_number_unsigned() || !entry.contains("result"))
      continue;
    records_[entry["index"].get<std::size_t>()] =
        Record{entry["timestep"].get<std::int64_t>(), entry["fingerprint"].get<std::uint64_t>(), entry["result"]};
  }
}

const nlohmann::json& FrameCheckpoint::resume(std::size_t index, const Frame& frame) const {
  const Record& record = records_.at(index);
  if (record.timestep != frame.timestep || record.fingerprint != frame_fingerprint(frame)) {
    std::ostringstream what;
    what << "--resume: frame " << index + 1 << " (timestep " << frame.timestep << ") is not the frame the checkpoint "
         << folder_ << " analysed (timestep " << record.timestep
         << (record.timestep == frame.timestep ? ", other atoms or box" : "")
         << "): the dumps changed since; run without --resume to start afresh";
    throw InputError(frame.source, 0, what.str());
  }
  return record.result;
}

// The folder and the run's description before this rank's first file in it (several ranks
// may each write the same description: the rename makes that harmless).
void FrameCheckpoint::begin() const {
  if (begun_) return;
  std::error_code error;
  if (!fs::create_directories(folder_, error) && !fs::is_directory(folder_))
    throw OutputError(folder_, "cannot create the checkpoint folder: " + error.message());
  if (!fs::exists(folder_ + "/run.json")) write_file_atomically(folder_ + "/run.json", run_);
  begun_ = true;
}

void FrameCheckpoint::save(std::size_t index, const Frame& frame, const nlohmann::json& result) const {
  begin();
  const nlohmann::json record = {{"index", index},
                                 {"timestep", frame.timestep},
                                 {"fingerprint", frame_fingerprint(frame)},
                                 {"run", run_digest_},
                                 {"result", result}};
  write_file_atomically(frame_file(folder_, index), frame_file_bytes(record));
}

std::string FrameCheckpoint::staged(const std::string& path) const {
  begin();
  return folder_ + "/" + fs::path(path).filename().string();
}

void FrameCheckpoint::publish() const {
  std::error_code error;
  if (!fs::is_directory(folder_, error)) return;
  const fs::path beside = fs::path(output_).parent_path();
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder_)) {
    const std::string name = entry.path().filename().string();
    if (is_staged(name, output_)) names.push_back(name);
  }
  // Every place is checked before any file moves, so a refusal leaves all of them staged.
  for (const std::string& name : names) {
    const fs::file_status status = fs::symlink_status(beside / name, error);
    if (fs::exists(status) && !fs::is_regular_file(status))
      throw OutputError((beside / name).string(), "exists and is not a regular file; it is not replaced (the frame "
                                                  "files stay in " + folder_ + " for --resume)");
  }
  for (const std::string& name : names) {
    fs::rename(fs::path(folder_) / name, beside / name, error);
    if (error) throw OutputError((beside / name).string(), "cannot move the finished file into place: " + error.message());
  }
}

void FrameCheckpoint::finish() const {
  std::error_code ignored;
  fs::remove_all(folder_, ignored);
}

}  // namespace jamvib
