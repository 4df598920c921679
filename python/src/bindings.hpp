#pragma once
// The pieces the binding files share: the lazily started PETSc session, the keyword
// arguments every contact-based object takes, and numpy views of library vectors. The
// bindings translate between Python and the analyzer library; every rule and default stays
// in the library (a keyword not given keeps the library's default).

#include <mpi.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/parallel/interruption.hpp"
#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/core/geometry/species.hpp"

namespace jamvib::python {

namespace py = pybind11;

void bind_errors(py::module_& module);
void bind_frames(py::module_& module);
void bind_structure(py::module_& module);
void bind_vibrations(py::module_& module);
void bind_cycle(py::module_& module);
void bind_mechanics(py::module_& module);

// MPI, PETSc and SLEPc, started on first use (serial: the work runs on PETSC_COMM_SELF)
// and finished at interpreter exit.
void ensure_petsc();

// Keyword arguments of an object's constructor: each read at most once; leftovers (a
// misspelt name) raise jamvib.UsageError naming them and the accepted ones.
class Keywords {
 public:
  Keywords(const std::string& owner, const py::kwargs& given);
  template <typename T>
  void get(const char* name, T& target) {
    if (const py::object* value = find(name)) target = value->cast<T>();
  }
  bool has(const char* name) const { return given_.contains(name); }
  // Raises for every keyword that no get() asked for.
  void finish() const;

 private:
  const py::object* find(const char* name);
  std::string owner_;
  py::dict given_;
  std::vector<std::string> accepted_;
  py::object current_;
};

// law="hooke"|"hertz"|"hertz/material", kn, youngs_modulus, poisson_ratio, walls (a list of
// "zlo", "x=1.5", ...: WallPlane::parse), as `jamvib structure` and `jamvib modes` take them.
ContactModel contact_model(Keywords& keywords);
// large_types, small_types.
void species(Keywords& keywords, core::SpeciesTypes& types);

// PETSC_COMM_SELF for None, else an mpi4py communicator (its ranks within MPI_COMM_WORLD).
MPI_Comm communicator(const py::object& comm);

// A read-only numpy view of `size` values at `data`, kept alive by `owner`.
template <typename T>
py::array_t<T> view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                    py::handle owner) {
  py::array_t<T> array(shape, strides, data, owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}
// A numpy copy of a vector.
template <typename T>
py::array_t<T> copy(const std::vector<T>& values) {
  py::array_t<T> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

// The result of an object's last compute(); read before one, it raises jamvib.UsageError.
template <typename Result>
class Computed {
 public:
  void set(Result result) {
    result_ = std::move(result);
    computed_ = true;
  }
  const Result& get() const {
    if (!computed_) throw UsageError("no result yet: call compute(...) first");
    return result_;
  }

 private:
  Result result_;
  bool computed_ = false;
};

// `work()` with the GIL released (heavy library calls: reading, assembly, solves).
template <typename Work>
auto without_gil(Work&& work) {
  py::gil_scoped_release released;
  return work();
}

// The InterruptCheck of a call from Python: takes the GIL and runs Python's signal handlers
// (PyErr_CheckSignals); when one raised (SIGINT: KeyboardInterrupt) it keeps that exception
// for raise_pending_signal and asks the library to stop.
bool python_signal_raised();
// Sets the exception python_signal_raised kept (KeyboardInterrupt when none was kept: another
// rank was interrupted).
void raise_pending_signal();

// `work()` with the GIL released and Ctrl-C watched (the library's interruption points,
// parallel/interruption.hpp): on SIGINT the library stops at its next point, freeing what it
// held, and the KeyboardInterrupt comes out of here; without one nothing changes.
template <typename Work>
auto interruptible(Work&& work) {
  const InterruptScope scope(&python_signal_raised);
  try {
    py::gil_scoped_release released;
    return work();
  } catch (const Interrupted&) {  // the GIL is back: `released` is gone
    raise_pending_signal();
    throw py::error_already_set();
  }
}

// A nlohmann::json value as Python objects (through the json module: NaN is None).
py::object to_python(const std::string& json_text);

}  // namespace jamvib::python
