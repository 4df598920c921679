#pragma once
// Typed errors of the analyzer library. Library code throws; only main() prints and
// chooses the exit code, so a caller embedding the library keeps control.

#include <stdexcept>
#include <string>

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

// A request that cannot be served as asked (bad option value, a size that would not fit).
class UsageError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An error that every MPI rank throws together, after agreeing on it (RankFailure): main()
// prints it once, on rank 0.
class CollectiveError : public std::runtime_error {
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
