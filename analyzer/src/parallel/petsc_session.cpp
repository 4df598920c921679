#include "jamvib/analyzer/parallel/petsc_session.hpp"

#include <dlfcn.h>
#include <slepcsys.h>

#include <cctype>
#include <climits>
#include <cstdlib>
#include <utility>

namespace jamvib {

void throw_petsc_failure(PetscErrorCode code, const char* call) {
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw PetscFailure(static_cast<int>(code), call, text ? text : "unknown error");
}

namespace {

// Every stage and event is registered at once, when the session starts (or, for a caller
// without a session, at the first scope), so that their ids are the same on every rank.
struct LogRegistry {
  PetscLogStage stages[static_cast<int>(LogStage::Moduli) + 1] = {};
  PetscLogEvent events[static_cast<int>(LogEvent::EpsSolve) + 1] = {};
  LogRegistry() {
    for (const auto& [stage, name] : {std::pair{LogStage::Assembly, "jamvib assembly"},
                                      std::pair{LogStage::Counts, "jamvib counts"},
                                      std::pair{LogStage::Eigensolve, "jamvib eigensolve"},
                                      std::pair{LogStage::Kpm, "jamvib kpm"}, std::pair{LogStage::Dense, "jamvib dense"},
                                      std::pair{LogStage::Moduli, "jamvib moduli"}})
      JAMVIB_PETSC_CALL(PetscLogStageRegister(name, &stages[static_cast<int>(stage)]));
    PetscClassId jamvib_class = 0;
    JAMVIB_PETSC_CALL(PetscClassIdRegister("jamvib", &jamvib_class));
    for (const auto& [event, name] : {std::pair{LogEvent::MumpsAnalysis, "jvMumpsAnalysis"},
                                      std::pair{LogEvent::MumpsFactorisation, "jvMumpsFactor"},
                                      std::pair{LogEvent::Inertia, "jvInertia"},
                                      std::pair{LogEvent::EpsSolve, "jvEPSSolve"}})
      JAMVIB_PETSC_CALL(PetscLogEventRegister(name, jamvib_class, &events[static_cast<int>(event)]));
  }
};

const LogRegistry& log_registry() {
  static const LogRegistry registry;
  return registry;
}

}  // namespace

LogStageScope::LogStageScope(LogStage stage) {
  JAMVIB_PETSC_CALL(PetscLogStagePush(log_registry().stages[static_cast<int>(stage)]));
}
// A pop that fails has nothing left to report to: its code is dropped.
LogStageScope::~LogStageScope() { static_cast<void>(PetscLogStagePop()); }

LogEventScope::LogEventScope(LogEvent event) : event_(log_registry().events[static_cast<int>(event)]) {
  JAMVIB_PETSC_CALL(PetscLogEventBegin(event_, 0, 0, 0, 0));
}
LogEventScope::~LogEventScope() { static_cast<void>(PetscLogEventEnd(event_, 0, 0, 0, 0)); }

PetscSession::PetscSession(int* argc, char*** argv) {
  const PetscErrorCode code = SlepcInitialize(argc, argv, nullptr, nullptr);
  if (code) throw PetscFailure(static_cast<int>(code), "SlepcInitialize", "cannot initialise MPI/PETSc/SLEPc");
  JAMVIB_PETSC_CALL(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr));
  static_cast<void>(log_registry());  // every rank, before any work
}

PetscSession::~PetscSession() {
  PetscPopErrorHandler();
  SlepcFinalize();
}

int PetscSession::rank() const {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  return rank;
}

int PetscSession::size() const {
  int size = 0;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  return size;
}

StackVersions stack_versions() {
  StackVersions versions;
  char buffer[256];
  if (PetscGetVersion(buffer, sizeof buffer) == 0) versions.petsc = buffer;
  if (SlepcGetVersion(buffer, sizeof buffer) == 0) versions.slepc = buffer;
  int length = 0;
  char mpi_version[MPI_MAX_LIBRARY_VERSION_STRING];
  if (MPI_Get_library_version(mpi_version, &length) == MPI_SUCCESS) {
    versions.mpi.assign(mpi_version, static_cast<size_t>(length));
    while (!versions.mpi.empty() && (versions.mpi.back() == '\n' || versions.mpi.back() == '\0'))
      versions.mpi.pop_back();
  }
  // Which library answers LAPACK's dsyev_ in this process: Debian's alternatives decide,
  // and the reference LAPACK is several times slower than OpenBLAS.
  Dl_info info{};
  if (void* symbol = dlsym(RTLD_DEFAULT, "dsyev_"); symbol && dladdr(symbol, &info) && info.dli_fname) {
    char resolved[PATH_MAX];
    versions.blas = realpath(info.dli_fname, resolved) ? resolved : info.dli_fname;
  }
  using ConfigFn = char* (*)();
  if (auto config = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config")))
    versions.blas += std::string(" (") + config() + ")";
  return versions;
}

namespace {
bool is_petsc_option(const std::string& token) {
  return token.size() > 2 && token[0] == '-' && std::isalpha(static_cast<unsigned char>(token[1]));
}
}  // namespace

SplitCommandLine split_petsc_options(int argc, const char* const* argv) {
  SplitCommandLine split;
  if (argc > 0) {
    split.own.emplace_back(argv[0]);
    split.petsc.emplace_back(argv[0]);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (!is_petsc_option(token)) {
      split.own.push_back(token);
      continue;
    }
    split.petsc.push_back(token);
    if (i + 1 < argc && !is_petsc_option(argv[i + 1]) && std::string(argv[i + 1]).rfind("--", 0) != 0)
      split.petsc.emplace_back(argv[++i]);
  }
  return split;
}

}  // namespace jamvib
