#pragma once
// Typed errors of the analyzer library. Library code throws; only main() prints and
// chooses the exit code, so a caller embedding the library keeps control.

#include <stdexcept>
#include <string>
#include <utility>

namespace jamvib {

// Bad input data: names the file and line and what was expected there.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, long line, const std::string& what)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what),
        file_(file), line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }

 private:
  std::string file_;
  long line_;
};

// A request that cannot be served as asked (a size that would not fit, options that
// contradict each other, a frame that does not exist).
class UsageError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One option of a request is out of range. The library names the quantity in its own
// terms ("the number of DOS bins"); `option()` is the library's name for it (the field of
// the options struct) and `problem()` the complaint, so the command line can say it with
// its own flag: "--bins must be at least 1".
class OptionError : public UsageError {
 public:
  OptionError(std::string option, const std::string& quantity, std::string problem)
      : UsageError(quantity + " " + problem), option_(std::move(option)), problem_(std::move(problem)) {}
  const std::string& option() const { return option_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string option_, problem_;
};

// A computation that failed on valid input (LAPACK's info != 0, a factorisation that
// broke down).
class NumericalError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An output that could not be written (missing folder, disk full, rename refused).
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& file, const std::string& what) : std::runtime_error(file + ": " + what), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// An error that every MPI rank throws together, after agreeing on it (RankFailure): main()
// prints it once, on rank 0. `prefix` names the rank it arose on ("rank 1: ", or empty);
// when it was an OptionError there, `option()` and `problem()` keep its parts, so the
// command line can still name its flag.
class CollectiveError : public std::runtime_error {
 public:
  explicit CollectiveError(const std::string& message, std::string prefix = std::string(),
                           std::string option = std::string(), std::string problem = std::string())
      : std::runtime_error(prefix + message), message_(message), prefix_(std::move(prefix)),
        option_(std::move(option)), problem_(std::move(problem)) {}
  const std::string& message() const { return message_; }
  const std::string& prefix() const { return prefix_; }
  const std::string& option() const { return option_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string message_, prefix_, option_, problem_;
};

// Long work stopped from outside (parallel/interruption.hpp: a host's check, such as the
// Python package's Ctrl-C), on every rank together; what it held was freed on the way out.
class Interrupted : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// PETSc or SLEPc reported an error; carries PETSc's own message and the failing call.
class PetscFailure : public std::runtime_error {
 public:
  PetscFailure(int code, const std::string& call, const std::string& message)
      : std::runtime_error("PETSc error " + std::to_string(code) + " in " + call + ": " + message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

}  // namespace jamvib
