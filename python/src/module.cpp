// The extension module jamvib._jamvib: the analyzer library's frames, structure and
// vibrations for Python (the package jamvib re-exports it).

#include <petscsys.h>
#include <slepcsys.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "bindings.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/parallel/petsc_session.hpp"

namespace jamvib::python {

namespace {
std::unique_ptr<PetscSession> session;
}

void ensure_petsc() {
  PetscBool initialised = PETSC_FALSE;
  PetscInitialized(&initialised);
  if (initialised) return;  // ours, or a host's (petsc4py): PETSc is started once per process
  // PETSc's own signal handlers would take SIGSEGV and SIGINT from the interpreter.
  static char program[] = "jamvib", no_signals[] = "-no_signal_handler";
  static char* arguments[] = {program, no_signals, nullptr};
  int count = 2;
  char** argv = arguments;
  session = std::make_unique<PetscSession>(&count, &argv);
  // Before the interpreter (and mpi4py's own atexit, registered earlier, which finalises
  // MPI) goes away.
  py::module_::import("atexit").attr("register")(py::cpp_function([] { session.reset(); }));
}

Keywords::Keywords(const std::string& owner, const py::kwargs& given) : owner_(owner), given_(given) {}

const py::object* Keywords::find(const char* name) {
  accepted_.push_back(name);
  if (!given_.contains(name)) return nullptr;
  current_ = given_[name];
  if (current_.is_none()) return nullptr;  // None: the library's default
  return &current_;
}

void Keywords::finish() const {
  std::string unknown;
  for (const auto& item : given_) {
    const std::string name = py::str(item.first);
    if (std::find(accepted_.begin(), accepted_.end(), name) == accepted_.end()) unknown += (unknown.empty() ? "" : ", ") + name;
  }
  if (unknown.empty()) return;
  std::string accepted;
  for (const std::string& name : accepted_) accepted += (accepted.empty() ? "" : ", ") + name;
  throw UsageError(owner_ + ": unknown keyword " + unknown + " (accepted: " + accepted + ")");
}

ContactModel contact_model(Keywords& keywords) {
  ContactLawRequest request;
  keywords.get("law", request.name);
  keywords.get("kn", request.kn);
  keywords.get("youngs_modulus", request.youngs_modulus);
  keywords.get("poisson_ratio", request.poisson_ratio);
  ContactModel model;
  model.law = contact_law(request, [](const std::string& name) { return name; });  // keywords as the library names them
  std::vector<std::string> walls;
  keywords.get("walls", walls);
  for (const std::string& wall : walls) model.walls.push_back(WallPlane::parse(wall));
  return model;
}

void species(Keywords& keywords, core::SpeciesTypes& types) {
  keywords.get("large_types", types.large);
  keywords.get("small_types", types.small);
  if (const int type = types.type_in_both())
    throw UsageError("atom type " + std::to_string(type) +
                     " is in both large_types and small_types; a type belongs to one species");
}

namespace {
thread_local PyObject *signal_type = nullptr, *signal_value = nullptr, *signal_traceback = nullptr;
}

bool python_signal_raised() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  Py_XDECREF(signal_type), Py_XDECREF(signal_value), Py_XDECREF(signal_traceback);
  PyErr_Fetch(&signal_type, &signal_value, &signal_traceback);
  return true;
}

void raise_pending_signal() {
  if (!signal_type) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    return;
  }
  PyErr_Restore(signal_type, signal_value, signal_traceback);  // hands the references over
  signal_type = signal_value = signal_traceback = nullptr;
}

py::object to_python(const std::string& json_text) { return py::module_::import("json").attr("loads")(json_text); }

}  // namespace jamvib::python

PYBIND11_MODULE(_jamvib, module) {
  module.doc() = "jamvib's analyzer library (frames, contacts, order, chi, dynamical matrix, modes) for Python";
  module.attr("__version__") = JAMVIB_VERSION;
  jamvib::python::bind_errors(module);
  jamvib::python::bind_frames(module);
  jamvib::python::bind_structure(module);
  jamvib::python::bind_vibrations(module);
  jamvib::python::bind_cycle(module);
  jamvib::python::bind_mechanics(module);
}
