#pragma once
// PETSc and SLEPc objects only through these handles, every PETSc call through
// JAMVIB_PETSC_CALL, every duration through Stopwatch.
//
// A handle destroys its object when it goes out of scope, also when a check throws
// half-way through a solve, so no code path leaks a Vec, Mat, EPS or factor. The session
// (petsc_session.hpp) installs PETSc's "return" error handler, so a failing call hands its
// code back and JAMVIB_PETSC_CALL throws PetscFailure with PETSc's own message.

#include <petscis.h>
#include <petscmat.h>
#include <petscvec.h>
#include <slepceps.h>

#include <chrono>
#include <utility>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

[[noreturn]] void throw_petsc_failure(PetscErrorCode code, const char* call);

#define JAMVIB_PETSC_CALL(call)                                                        \
  do {                                                                                 \
    const PetscErrorCode jamvib_petsc_code_ = (call);                                  \
    if (jamvib_petsc_code_) ::jamvib::throw_petsc_failure(jamvib_petsc_code_, #call); \
  } while (0)

// Owns one PETSc object. It converts to the raw object, so it is passed to PETSc calls as
// is; `out()` hands PETSc the slot a creating call fills (VecDuplicate(v, copy.out())).
template <typename Object, PetscErrorCode (*Destroy)(Object*)>
class PetscHandle {
 public:
  PetscHandle() = default;
  PetscHandle(const PetscHandle&) = delete;
  PetscHandle& operator=(const PetscHandle&) = delete;
  PetscHandle(PetscHandle&& other) noexcept : object_(std::exchange(other.object_, nullptr)) {}
  PetscHandle& operator=(PetscHandle&& other) noexcept {
    if (this != &other) {
      reset();
      object_ = std::exchange(other.object_, nullptr);
    }
    return *this;
  }
  ~PetscHandle() { reset(); }

  operator Object() const { return object_; }
  Object get() const { return object_; }
  Object* out() {
    reset();
    return &object_;
  }
  // A destroy that fails has nothing left to report to: its code is dropped.
  void reset() {
    if (object_) static_cast<void>(Destroy(&object_));
    object_ = nullptr;
  }

 private:
  Object object_ = nullptr;
};

using VecHandle = PetscHandle<Vec, VecDestroy>;
using MatHandle = PetscHandle<Mat, MatDestroy>;
using IsHandle = PetscHandle<IS, ISDestroy>;
using ScatterHandle = PetscHandle<VecScatter, VecScatterDestroy>;
using EpsHandle = PetscHandle<EPS, EPSDestroy>;
using KspHandle = PetscHandle<KSP, KSPDestroy>;

// PETSc log stages and events of a frame's work, so that -log_view shows where its time
// goes: stages for the assembly of the dynamical matrix, the eigenvalue counts (MUMPS
// inertia), the SLEPc eigensolves, the kernel polynomial moments and the dense solve;
// events for each MUMPS analysis, numeric factorisation, inertia read and SLEPc solve.
// Registered with PETSc on first use; a scope pushes (begins) on construction and pops
// (ends) when it closes, also when a check throws inside it.
enum class LogStage { Assembly, Counts, Eigensolve, Kpm, Dense, Moduli };
enum class LogEvent { MumpsAnalysis, MumpsFactorisation, Inertia, EpsSolve };

class LogStageScope {
 public:
  explicit LogStageScope(LogStage stage);
  ~LogStageScope();
  LogStageScope(const LogStageScope&) = delete;
  LogStageScope& operator=(const LogStageScope&) = delete;
};

class LogEventScope {
 public:
  explicit LogEventScope(LogEvent event);
  ~LogEventScope();
  LogEventScope(const LogEventScope&) = delete;
  LogEventScope& operator=(const LogEventScope&) = delete;

 private:
  PetscLogEvent event_;
};

// Wall-clock seconds since construction (or the last restart): the one timer of the
// analyzer's stages and solves.
class Stopwatch {
 public:
  Stopwatch() : start_(clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(clock::now() - start_).count(); }
  void restart() { start_ = clock::now(); }

 private:
  using clock = std::chrono::steady_clock;
  clock::time_point start_;
};

}  // namespace jamvib
