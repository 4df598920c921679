#include "jamvib/analyzer/parallel/interruption.hpp"

#include "jamvib/analyzer/parallel/petsc_handles.hpp"

namespace jamvib {

namespace {

thread_local InterruptCheck installed = nullptr;

struct MonitorState {
  bool interrupted = false;
};

PetscErrorCode interrupt_monitor(EPS eps, PetscInt, PetscInt, PetscScalar*, PetscScalar*, PetscReal*, PetscInt,
                                 void* context) {
  auto* state = static_cast<MonitorState*>(context);
  if (!interrupt_requested(PetscObjectComm(reinterpret_cast<PetscObject>(eps)))) return 0;
  state->interrupted = true;
  return PETSC_ERR_USER;  // the session's return error handler: EPSSolve hands it back, nothing printed
}

}  // namespace

InterruptScope::InterruptScope(InterruptCheck check) : previous_(installed) { installed = check; }
InterruptScope::~InterruptScope() { installed = previous_; }

bool interrupt_requested(MPI_Comm comm) {
  if (!installed) return false;
  int local = installed() ? 1 : 0, any = local;
  int ranks = 1;
  MPI_Comm_size(comm, &ranks);
  // Every rank stops at the same point, or none does (a rank alone in a collective waits for ever).
  if (ranks > 1) MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_LOR, comm);
  return any != 0;
}

void throw_if_interrupted(MPI_Comm comm, const char* where) {
  if (interrupt_requested(comm)) throw Interrupted(std::string("interrupted ") + where);
}

void solve_interruptibly(EPS eps) {
  MonitorState state;
  if (installed) JAMVIB_PETSC_CALL(EPSMonitorSet(eps, interrupt_monitor, &state, nullptr));
  const PetscErrorCode code = EPSSolve(eps);
  if (installed) static_cast<void>(EPSMonitorCancel(eps));  // `state` goes out of scope here
  if (state.interrupted) throw Interrupted("interrupted during the eigensolve (Krylov-Schur restart)");
  if (code) throw_petsc_failure(code, "EPSSolve(eps.get())");
}

}  // namespace jamvib
