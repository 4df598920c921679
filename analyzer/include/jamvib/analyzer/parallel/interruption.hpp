#pragma once
// Stopping long work from outside: a host (the Python package, for Ctrl-C) installs a check
// for the duration of a call, and the solvers ask it where every rank of their communicator
// stands together — at each Krylov–Schur restart (near, lowest; spectrum slicing calls no
// monitor, so a window solve is one step), before each MUMPS factorisation of the counts,
// before each KPM probe, between the stages of analyse_modes. When the check answers
// yes on any rank, every rank throws Interrupted there, so the handles unwind and free every
// PETSc object and the next call starts clean. Without a check (the CLI) nothing is asked
// and nothing changes; a check changes no result, it only stops the work.

#include <mpi.h>
#include <slepceps.h>

#include "jamvib/analyzer/errors.hpp"

namespace jamvib {

// True: stop. Called on the thread that runs the work (with whatever locks the host holds
// released: the Python package takes the GIL inside its check).
using InterruptCheck = bool (*)();

// Installs `check` on this thread for the scope's lifetime (the previous one back after).
class InterruptScope {
 public:
  explicit InterruptScope(InterruptCheck check);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  InterruptCheck previous_;
};

// Whether the installed check asks to stop on any rank of `comm` (collective when a check
// is installed: one MPI_Allreduce over `comm`; false at once without one).
bool interrupt_requested(MPI_Comm comm);
// Throws Interrupted on every rank when interrupt_requested(comm); `where` names the stage.
void throw_if_interrupted(MPI_Comm comm, const char* where);

// An EPSSolve that stops at a restart when interrupt_requested: a SLEPc monitor that asks
// and, on yes, makes EPSSolve return an error, which solve() turns into Interrupted (any
// other failure stays a PetscFailure). The monitor is attached only when a check is
// installed, after EPSSetFromOptions (so -eps_monitor_cancel cannot remove it).
void solve_interruptibly(EPS eps);

}  // namespace jamvib
