// The library's typed errors (analyzer/errors.hpp) as Python exceptions under jamvib.Error,
// with the library's messages (what the CLI prints after "jamvib: ").

#include "bindings.hpp"
#include "jamvib/analyzer/errors.hpp"

namespace jamvib::python {

namespace {

// The exception classes, created once with the module.
struct Classes {
  py::object error, input, usage, option, numerical, output, collective, petsc;
};
Classes* classes = nullptr;

py::object make_class(py::module_& module, const char* name, py::object bases, const char* doc) {
  py::dict namespace_;
  namespace_["__doc__"] = doc;
  namespace_["__module__"] = "jamvib";
  py::object type = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(&PyType_Type));
  py::object created = type(name, bases, namespace_);
  module.attr(name) = created;
  return created;
}

void raise(const py::object& type, const std::string& message, const py::dict& attributes = {}) {
  py::object instance = type(message);
  for (const auto& item : attributes) instance.attr(item.first) = item.second;
  PyErr_SetObject(type.ptr(), instance.ptr());
}

}  // namespace

void bind_errors(py::module_& module) {
  auto* c = new Classes;  // lives as long as the interpreter: the translator below uses it
  const py::object exception = py::reinterpret_borrow<py::object>(PyExc_Exception);
  const py::object value_error = py::reinterpret_borrow<py::object>(PyExc_ValueError);
  c->error = make_class(module, "Error", py::make_tuple(exception), "Base class of every error jamvib raises.");
  c->input = make_class(module, "InputError", py::make_tuple(c->error, value_error),
                        "Bad input data (a dump, or arrays given to Frame): says where and what was expected. "
                        "Attributes: file, line (0 when none).");
  c->usage = make_class(module, "UsageError", py::make_tuple(c->error, value_error),
                        "A request that cannot be served as asked (options that contradict each other, an unknown "
                        "keyword, a frame that does not exist).");
  c->option = make_class(module, "OptionError", py::make_tuple(c->usage),
                         "One option out of range. Attributes: option (the library's name for it), problem.");
  c->numerical = make_class(module, "NumericalError", py::make_tuple(c->error, py::reinterpret_borrow<py::object>(PyExc_ArithmeticError)),
                            "A computation that failed on valid input (LAPACK, a factorisation).");
  c->output = make_class(module, "OutputError", py::make_tuple(c->error, py::reinterpret_borrow<py::object>(PyExc_OSError)),
                         "An output that could not be written. Attribute: file.");
  c->collective = make_class(module, "CollectiveError", py::make_tuple(c->error),
                             "An error every MPI rank raised together.");
  c->petsc = make_class(module, "PetscError", py::make_tuple(c->error),
                        "PETSc or SLEPc reported an error (its code and message). Attribute: code.");
  classes = c;
  // Most derived first: OptionError before UsageError.
  py::register_exception_translator([](std::exception_ptr pending) {
    if (!pending) return;
    try {
      std::rethrow_exception(pending);
    } catch (const OptionError& e) {
      py::dict attributes;
      attributes["option"] = e.option();
      attributes["problem"] = e.problem();
      raise(classes->option, e.what(), attributes);
    } catch (const UsageError& e) {
      raise(classes->usage, e.what());
    } catch (const InputError& e) {
      py::dict attributes;
      attributes["file"] = e.file();
      attributes["line"] = e.line();
      raise(classes->input, e.what(), attributes);
    } catch (const NumericalError& e) {
      raise(classes->numerical, e.what());
    } catch (const OutputError& e) {
      py::dict attributes;
      attributes["file"] = e.file();
      raise(classes->output, e.what(), attributes);
    } catch (const CollectiveError& e) {
      raise(classes->collective, e.what());
    } catch (const Interrupted&) {  // stopped by a check outside interruptible(): Ctrl-C
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const PetscFailure& e) {
      py::dict attributes;
      attributes["code"] = e.code();
      raise(classes->petsc, e.what(), attributes);
    }
  });
}

}  // namespace jamvib::python
