// jamvib.Moduli: the elastic constants of a frame, the call `jamvib moduli` makes per frame
// (analyzer/mechanics/moduli.hpp).

#include <memory>

#include "bindings.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/mechanics/moduli.hpp"

namespace jamvib::python {

namespace {

using FramePtr = std::shared_ptr<Frame>;

struct Moduli {
  ModuliOptions options;
  Computed<std::pair<ModuliResult, FramePtr>> result;

  explicit Moduli(const py::kwargs& kwargs) {
    Keywords keywords("Moduli", kwargs);
    options.contacts = contact_model(keywords);
    keywords.get("zmin", options.minimum_contacts);
    keywords.get("zero_tol", options.zero_tolerance);
    keywords.finish();
  }

  Moduli& compute(const FramePtr& frame, const py::object& comm) {
    if (!frame) throw UsageError("Moduli.compute needs a jamvib.Frame");
    ensure_petsc();
    const MPI_Comm solve_comm = communicator(comm);
    result.set({interruptible([&] { return elastic_moduli(solve_comm, *frame, options); }), frame});
    return *this;
  }
  const ModuliResult& done() const { return result.get().first; }
};

// A row-major Voigt matrix as a (v, v) numpy array.
py::array_t<double> voigt(const ModuliResult& r, const std::vector<double>& values) {
  py::array_t<double> array({static_cast<py::ssize_t>(r.voigt), static_cast<py::ssize_t>(r.voigt)});
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

py::dict isotropic(const ModuliResult& r, const ModuliResult::Isotropic& m) {
  py::dict d;
  d["B"] = m.bulk, d["G"] = m.shear;
  if (r.dimension == 2) d["G_xy"] = m.shear_simple, d["G_pure"] = m.shear_pure;
  return d;
}

}  // namespace

void bind_mechanics(py::module_& module) {
  py::class_<Moduli>(module, "Moduli", R"doc(
Moduli(**keywords).compute(frame, comm=None)

The linear elastic constants of a periodic frame at force balance, as `jamvib moduli`
computes them (docs/analyzer.md, "Elastic moduli"): the stress-strain (Birch) coefficients
C_IJ = d sigma_I / d epsilon_J (Voigt: 2d xx yy xy, 3d xx yy zz yz xz xy; engineering shear
strains; Cauchy stress, tension positive) = affine (Born + prestress) + nonaffine
(-Xi^T H^+ Xi / V), from one factorisation of the Hessian (rattlers removed).

Keywords: law, kn, youngs_modulus, poisson_ratio (as Contacts; walls are refused), zmin
(rattlers have fewer contacts, default d + 1), zero_tol (more than d eigenvalues of the Hessian
below zero_tol ||H||_inf make the frame floppy).

A floppy or unstable frame is not an error: `status` says so, `reason` why, and the
constants are NaN. comm: an mpi4py communicator to solve on (every rank calls compute with
the same frame).)doc")
      .def(py::init<const py::kwargs&>())
      .def("compute", &Moduli::compute, py::arg("frame"), py::arg("comm") = py::none(),
           py::return_value_policy::reference_internal, "Computes the frame's constants; returns self")
      .def_property_readonly("status", [](const Moduli& s) { return std::string(status_name(s.done().status)); },
                             "'stable', 'floppy', 'unstable' or 'no_network'")
      .def_property_readonly("reason", [](const Moduli& s) { return s.done().reason; }, "why the constants are NaN")
      .def_property_readonly("tensor", [](const Moduli& s) { return voigt(s.done(), s.done().total); },
                             "C_IJ, the Voigt matrix (3x3 in 2d, 6x6 in 3d)")
      .def_property_readonly("affine", [](const Moduli& s) { return voigt(s.done(), s.done().affine); },
                             "the affine part: Born + prestress")
      .def_property_readonly("nonaffine", [](const Moduli& s) { return voigt(s.done(), s.done().nonaffine); },
                             "the nonaffine part -Xi^T H^+ Xi / V (negative semidefinite)")
      .def_property_readonly("bulk", [](const Moduli& s) { return s.done().total_moduli.bulk; }, "B")
      .def_property_readonly("shear", [](const Moduli& s) { return s.done().total_moduli.shear; },
                             "G (2d: the mean of G_xy and G_pure; 3d: Voigt's average)")
      .def_property_readonly("moduli",
                             [](const Moduli& s) {
                               py::dict d;
                               d["total"] = isotropic(s.done(), s.done().total_moduli);
                               d["affine"] = isotropic(s.done(), s.done().affine_moduli);
                               d["nonaffine"] = isotropic(s.done(), s.done().nonaffine_moduli);
                               return d;
                             },
                             "B, G (and in 2d G_xy, G_pure) of the total, affine and nonaffine parts")
      .def_property_readonly("pressure", [](const Moduli& s) { return s.done().pressure; })
      .def_property_readonly("relative_residuals", [](const Moduli& s) { return copy(s.done().relative_residuals); },
                             "the backward error of each of the d(d+1)/2 solves")
      .def_property_readonly("force_imbalance", [](const Moduli& s) { return s.done().force_imbalance; },
                             "largest net force on a particle over the mean contact force")
      .def_property_readonly("particles", [](const Moduli& s) { return s.done().particles; })
      .def_property_readonly("rattlers", [](const Moduli& s) { return s.done().rattlers; })
      .def_property_readonly("contacts", [](const Moduli& s) { return s.done().contacts; })
      .def_property_readonly("row",
                             [](const Moduli& s) { return moduli_row(*s.result.get().second, s.done()); },
                             "the frame's row of `jamvib moduli`'s table (CSV text)")
      .def_property_readonly(
          "diagnostics",
          [](const Moduli& s) { return to_python(moduli_json(*s.result.get().second, s.done()).dump()); },
          "the frame's entry of `jamvib moduli`'s JSON summary");
}

}  // namespace jamvib::python
