#pragma once
// Restartable multi-frame analyses. A run saves each frame's result as soon as it is made,
// one complete file per frame (written atomically) in OUTPUT.checkpoint/, beside what
// must match for the results to be the same: the subcommand, its options, the inputs and
// the versions. A run stopped midway (killed, out of time, a frame that failed) and
// started again with --resume takes the frames it had finished from there, after checking
// that each is the frame its result was made from, and analyses only the rest. The
// checkpoint is removed once the run's own outputs are written.

#include <mpi.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "jamvib/analyzer/io/frames.hpp"

namespace jamvib {

// What identifies a frame's data: its timestep, atom count, box and every id, type,
// position and radius, hashed bit for bit (64-bit FNV-1a). The same frame read from a text
// dump (%.17g) and a binary one has the same fingerprint.
std::uint64_t frame_fingerprint(const Frame& frame);

class FrameCheckpoint {
 public:
  // Collective over `comm`. The checkpoint of the output path `output` is the folder
  // OUTPUT.checkpoint/. Without `resume` an earlier one is discarded and a new one begun.
  // With it, an earlier one whose `run` (subcommand, options, inputs, versions) differs is
  // refused (UsageError naming the first difference and the way out); none at all starts
  // afresh. A frame file that cannot be read, whose content does not match its digest, or
  // that carries another run's digest is never used: its frame is analysed again (a
  // warning says so).
  FrameCheckpoint(MPI_Comm comm, const std::string& output, nlohmann::json run, bool resume);

  // Whether the frame with this index (in the order of selection) was finished before;
  // the same answer on every rank.
  bool done(std::size_t index) const { return records_.count(index) > 0; }
  // That frame's saved result, once `frame` is shown to be the frame it was made from
  // (InputError otherwise: the dumps changed since).
  const nlohmann::json& resume(std::size_t index, const Frame& frame) const;
  // Saves a finished frame's result; called by the rank that analysed it, after the
  // frame's own files are written.
  void save(std::size_t index, const Frame& frame, const nlohmann::json& result) const;
  // Where a frame's own output file (PREFIX.<step>.dos.csv beside the output) is written
  // until the run is complete: inside the checkpoint, so that a run that fails leaves no
  // per-frame file outside it and a resumed run still has those of its finished frames.
  std::string staged(const std::string& path) const;
  // Moves the staged files to their places beside the output: rank 0, after every rank
  // has written its frames (the gather) and before the run's table. A place that exists
  // and is not a regular file is an OutputError (the files stay staged for --resume).
  void publish() const;
  // The number of frames taken from an earlier run.
  std::size_t resumed() const { return records_.size(); }
  const std::string& folder() const { return folder_; }
  // Removes the checkpoint: rank 0, once every rank has saved its last frame (after the
  // gather of the results) and the run's outputs are written.
  void finish() const;

 private:
  void begin() const;
  struct Record {
    std::int64_t timestep = 0;
    std::uint64_t fingerprint = 0;
    nlohmann::json result;
  };
  std::string output_;
  std::string folder_;
  std::string run_;             // the run's description, as run.json holds it
  std::uint64_t run_digest_;    // its digest, which every frame file of this run carries
  mutable bool begun_ = false;  // this rank has the folder and run.json
  std::map<std::size_t, Record> records_;
};

}  // namespace jamvib
