// jamvib.DynamicalMatrix and jamvib.Modes: the dynamical matrix in PETSc (as `jamvib modes`
// assembles it) handed to SciPy, and analyse_modes, the call `jamvib modes` makes per frame.

#include <memory>

#include "bindings.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/analyzer/vibrations/eigensolver.hpp"
#include "jamvib/analyzer/vibrations/vibrations.hpp"

namespace jamvib::python {

// PETSC_COMM_SELF for None, else an mpi4py communicator (through its Fortran handle, so that
// no mpi4py header is needed); its ranks must be within PETSC_COMM_WORLD (MPI_COMM_WORLD).
MPI_Comm communicator(const py::object& comm) {
  if (comm.is_none()) return PETSC_COMM_SELF;
  if (!py::hasattr(comm, "py2f")) throw UsageError("comm must be an mpi4py communicator (mpi4py.MPI.Comm) or None");
  return MPI_Comm_f2c(comm.attr("py2f")().cast<MPI_Fint>());
}

namespace {

using FramePtr = std::shared_ptr<Frame>;

// The matrix keywords of `jamvib modes`: the contact law and walls, unstressed,
// keep_rattlers, zmin, masses, density.
void matrix_options(Keywords& keywords, DynamicalMatrixOptions& options) {
  options.contacts = contact_model(keywords);
  bool unstressed = false, keep_rattlers = false;
  std::string masses = "unit";
  keywords.get("unstressed", unstressed);
  keywords.get("keep_rattlers", keep_rattlers);
  keywords.get("zmin", options.minimum_contacts);
  keywords.get("masses", masses);
  keywords.get("density", options.density);
  options.stressed = !unstressed;
  options.remove_rattlers = !keep_rattlers;
  if (masses != "unit" && masses != "dump" && masses != "density")
    throw UsageError("masses must be unit, dump or density, got '" + masses + "'");
  options.masses = masses == "dump"      ? DynamicalMatrixOptions::Masses::Dump
                   : masses == "density" ? DynamicalMatrixOptions::Masses::Density
                                         : DynamicalMatrixOptions::Masses::Unit;
}

// (N,) True for the frame's particles that are not rows of the matrix (rattlers removed).
py::array_t<bool> outside_rows(std::size_t particles, const std::vector<int>& rows_particle) {
  py::array_t<bool> out(static_cast<py::ssize_t>(particles));
  std::fill(out.mutable_data(), out.mutable_data() + particles, true);
  for (int particle : rows_particle) out.mutable_data()[particle] = false;
  return out;
}

struct PyDynamicalMatrix {
  DynamicalMatrixOptions options;
  py::object matrix = py::none();
  std::vector<int> particles;
  std::vector<double> masses;
  std::size_t frame_particles = 0, contacts = 0;
  double mean_stiffness = 0.0;
  int dimension = 0;

  explicit PyDynamicalMatrix(const py::kwargs& kwargs) {
    Keywords keywords("DynamicalMatrix", kwargs);
    matrix_options(keywords, options);
    keywords.finish();
  }

  PyDynamicalMatrix& compute(const FramePtr& frame) {
    if (!frame) throw UsageError("DynamicalMatrix.compute needs a jamvib.Frame");
    ensure_petsc();
    GatheredMatrix gathered;
    {
      py::gil_scoped_release released;
      const DynamicalMatrix assembled(PETSC_COMM_SELF, *frame, options);
      gathered = gather_matrix(assembled.matrix());
      particles = assembled.particles();
      masses = assembled.masses();
      contacts = assembled.contacts();
      mean_stiffness = assembled.mean_stiffness();
      dimension = assembled.dimension();
    }
    frame_particles = frame->size();
    const py::module_ sparse = py::module_::import("scipy.sparse");
    const auto n = static_cast<py::ssize_t>(gathered.size);
    matrix = sparse.attr("coo_matrix")(py::make_tuple(copy(gathered.values), py::make_tuple(copy(gathered.rows), copy(gathered.columns))),
                                       py::make_tuple(n, n))
                 .attr("tocsr")();
    return *this;
  }
  void done() const {
    if (matrix.is_none()) throw UsageError("no result yet: call compute(frame) first");
  }
};

struct Modes {
  ModesOptions options;
  Computed<ModesResult> result;

  explicit Modes(const py::kwargs& kwargs) {
    Keywords keywords("Modes", kwargs);
    ModesOptions& o = options;
    std::string method = method_name(o.method), estimator = alpha_estimator_name(o.alpha_estimator);
    keywords.get("method", method);
    o.method = parse_modes_method(method);
    keywords.get("nev", o.count);
    keywords.get("target_omega", o.target_omega);
    std::vector<double> window, alpha_window;
    keywords.get("window", window);
    keywords.get("bins", o.bins);
    keywords.get("dos", o.dos);
    keywords.get("bins_per_decade", o.bins_per_decade);
    bool linear = false, vectors = false;
    keywords.get("linear", linear);
    o.log_bins = !linear;
    keywords.get("omega_min", o.omega_min);
    keywords.get("omega_max", o.omega_max);
    keywords.get("zero_tol", o.zero_tolerance);
    keywords.get("alpha_window", alpha_window);
    keywords.get("alpha_estimator", estimator);
    o.alpha_estimator = parse_alpha_estimator(estimator);
    keywords.get("bootstrap", o.bootstrap);
    keywords.get("kpm_moments", o.kpm_moments);
    keywords.get("kpm_probes", o.kpm_probes);
    keywords.get("tol", o.settings.tolerance);
    keywords.get("max_it", o.settings.max_iterations);
    keywords.get("vectors", vectors);
    double memory_limit_gib = 0.0;
    keywords.get("memory_limit", memory_limit_gib);
    o.memory_limit_bytes = memory_limit_gib * 1073741824.0;
    keywords.get("auto_dense_dofs", o.auto_dense_dofs);
    matrix_options(keywords, o.matrix);
    const bool nev_given = keywords.has("nev") && !kwargs["nev"].is_none();
    keywords.finish();
    // As `jamvib modes` resolves them (analyzer/src/cli/modes.cpp).
    o.settings.vectors = vectors || o.method == ModesMethod::Target;
    if (!window.empty()) {
      if (window.size() != 2) throw UsageError("window must be (omega_a, omega_b)");
      o.window_lower = window[0], o.window_upper = window[1];
    }
    if (!alpha_window.empty()) {
      if (alpha_window.size() != 2) throw UsageError("alpha_window must be (lower, upper) in units of omega_0");
      o.alpha_lower = alpha_window[0], o.alpha_upper = alpha_window[1];
    }
    if (o.method == ModesMethod::Auto && nev_given) o.auto_lowest = o.count;
    check_modes_options(o);
  }

  Modes& compute(const FramePtr& frame, const std::string& export_matrix, const py::object& comm) {
    if (!frame) throw UsageError("Modes.compute needs a jamvib.Frame");
    ensure_petsc();
    const MPI_Comm solve_comm = communicator(comm);
    ModesOptions frame_options = options;
    frame_options.matrix_market = export_matrix;
    result.set(interruptible([&] { return analyse_modes(solve_comm, *frame, frame_options); }));
    return *this;
  }
  const ModesResult& done() const { return result.get(); }
};

py::dict alpha_dict(const AlphaFit& fit) {
  py::dict d;
  d["valid"] = fit.valid, d["alpha"] = fit.alpha, d["error"] = fit.error, d["lower"] = fit.lower, d["upper"] = fit.upper;
  d["modes"] = fit.modes, d["estimator"] = fit.estimator, d["note"] = fit.note;
  return d;
}

}  // namespace

void bind_vibrations(py::module_& module) {
  const char* matrix_keywords =
      "law, kn, youngs_modulus, poisson_ratio, walls   the contact law and walls (as Contacts)\n"
      "unstressed     True: drop the (f/r)(I - nn) term\n"
      "keep_rattlers  True: keep rattlers in the matrix\n"
      "zmin           rattlers have fewer contacts (default d + 1)\n"
      "masses         'unit' (default), 'dump' (the mass column) or 'density'; density: rho\n";
  py::class_<PyDynamicalMatrix>(module, "DynamicalMatrix",
                                (std::string("The dynamical matrix of a frame as a scipy.sparse.csr_matrix (assembled by the "
                                             "same PETSc code as `jamvib modes`; rattlers removed unless kept).\n\n"
                                             "DynamicalMatrix(**keywords).compute(frame)\n\n") + matrix_keywords).c_str())
      .def(py::init<const py::kwargs&>())
      .def("compute", &PyDynamicalMatrix::compute, py::arg("frame"), py::return_value_policy::reference_internal,
           "Assembles the frame's matrix; returns self.")
      .def_property_readonly("matrix", [](const PyDynamicalMatrix& s) { s.done(); return s.matrix; },
                             "scipy.sparse.csr_matrix, d x d blocks, one block row per particle of `particles`")
      .def_property_readonly("particles", [](const PyDynamicalMatrix& s) { s.done(); return copy(s.particles); },
                             "frame index of the particle behind each block row (the dof map: row d*k + a is "
                             "particle particles[k], axis a)")
      .def_property_readonly("rattler_mask", [](const PyDynamicalMatrix& s) { s.done(); return outside_rows(s.frame_particles, s.particles); },
                             "(N,) True for the particles removed from the matrix as rattlers")
      .def_property_readonly("masses", [](const PyDynamicalMatrix& s) { s.done(); return copy(s.masses); })
      .def_property_readonly("contacts", [](const PyDynamicalMatrix& s) { s.done(); return s.contacts; },
                             "pairs and wall contacts, before rattler removal")
      .def_property_readonly("mean_stiffness", [](const PyDynamicalMatrix& s) { s.done(); return s.mean_stiffness; })
      .def_property_readonly("dimension", [](const PyDynamicalMatrix& s) { s.done(); return s.dimension; });

  py::class_<Modes>(module, "Modes", (std::string(R"doc(
The vibrational modes of a frame: eigenvalues, the DOS g(omega) on the fixed grid, alpha
of g ~ omega^alpha with its error, zero and negative modes, and the diagnostics of
`jamvib modes` (the same analyse_modes, serial, PETSc/SLEPc started on first use).

Modes(**keywords).compute(frame, export_matrix="", comm=None)

method      'auto' (default), 'dense', 'lowest', 'window', 'inertia', 'target', 'kpm'
nev         lowest/target: number of modes (default 100)
target_omega, window=(omega_a, omega_b), bins, dos (False: no histogram), bins_per_decade,
linear, omega_min, omega_max, zero_tol, alpha_window=(lo, hi) in omega_0,
alpha_estimator ('bins', 'cumulative', 'none'), bootstrap, kpm_moments, kpm_probes,
tol, max_it, vectors, memory_limit (GiB), auto_dense_dofs: as the CLI's flags
)doc") + matrix_keywords +
                             "PETSc/SLEPc options (-eps_*, -st_*) come from the environment variable PETSC_OPTIONS, "
                             "read when PETSc starts.\n\nCtrl-C during compute raises KeyboardInterrupt at the solver's "
                             "next restart or factorisation (dense and window: when their one library call returns); "
                             "the object keeps its previous result and the next compute runs normally.").c_str())
      .def(py::init<const py::kwargs&>())
      .def("compute", &Modes::compute, py::arg("frame"), py::arg("export_matrix") = "", py::arg("comm") = py::none(),
           py::return_value_policy::reference_internal,
           "Solves the frame; export_matrix: also write its matrix there (Matrix Market); comm: an mpi4py "
           "communicator to solve on (every rank calls compute with the same frame, as `mpiexec jamvib modes` "
           "runs; eigenvectors are on rank 0), default serial. Returns self.")
      .def_property_readonly("method", [](const Modes& s) { return s.done().method; }, "the method that ran")
      .def_property_readonly("eigenvalues", [](const Modes& s) { return copy(s.done().solution.eigenvalues); },
                             "ascending eigenvalues lambda = omega^2 (empty for inertia, kpm)")
      .def_property_readonly("relative_residuals", [](const Modes& s) { return copy(s.done().solution.relative_residuals); })
      .def_property_readonly(
          "vectors",
          [](const Modes& s) -> py::object {
            const auto& vectors = s.done().solution.vectors;
            if (vectors.empty()) return py::none();
            py::array_t<double> out({static_cast<py::ssize_t>(vectors.size()), static_cast<py::ssize_t>(vectors[0].size())});
            for (std::size_t k = 0; k < vectors.size(); ++k)
              std::copy(vectors[k].begin(), vectors[k].end(), out.mutable_data() + k * vectors[0].size());
            return std::move(out);
          },
          "(K, dofs) eigenvectors (with vectors=True or method 'target'), None otherwise")
      .def_property_readonly(
          "vectors_by_atom",
          [](const Modes& s) -> py::object {
            const ModesResult& r = s.done();
            if (r.solution.vectors.empty()) return py::none();
            const auto modes = static_cast<py::ssize_t>(r.solution.vectors.size());
            const auto atoms = static_cast<py::ssize_t>(r.particles), d = static_cast<py::ssize_t>(r.dimension);
            py::array_t<double> out({modes, atoms, d});
            for (py::ssize_t k = 0; k < modes; ++k) {
              const std::vector<double> by_atom = mode_vector_by_atom(r, static_cast<std::size_t>(k), r.particles);
              std::copy(by_atom.begin(), by_atom.end(), out.mutable_data() + k * atoms * d);
            }
            return std::move(out);
          },
          "(K, N, d) eigenvectors per atom of the frame (vectors[k, d*j + a] at atom particles[j], axis a); "
          "rattlers, which are not in the matrix, are 0 (as in `jamvib modes --vectors`'s tables); None without vectors")
      .def_property_readonly("dos_edges", [](const Modes& s) { return copy(s.done().dos.edges); }, "bins + 1 frequencies")
      .def_property_readonly("dos_counts", [](const Modes& s) { return copy(s.done().dos.counts); }, "nonzero modes per bin")
      .def_property_readonly(
          "dos",
          [](const Modes& s) {
            const DosHistogram& dos = s.done().dos;
            std::vector<double> g(dos.counts.size());
            for (std::size_t b = 0; b < g.size(); ++b) g[b] = dos.density(b);
            return copy(g);
          },
          "g(omega) per bin, normalised over the nonzero modes")
      .def_property_readonly("dos_complete", [](const Modes& s) {
            std::vector<bool> c(s.done().dos.complete.begin(), s.done().dos.complete.end());
            return c; }, "per bin: False where a partial spectrum does not cover it")
      .def_property_readonly("alpha", [](const Modes& s) { return s.done().alpha.alpha; }, "alpha over the window")
      .def_property_readonly("alpha_error", [](const Modes& s) { return s.done().alpha.error; })
      .def_property_readonly("alpha_fit", [](const Modes& s) { return alpha_dict(s.done().alpha); },
                             "the fit: valid, alpha, error, window, modes, estimator, note")
      .def_property_readonly("alpha_shifted",
                             [](const Modes& s) { return py::make_tuple(alpha_dict(s.done().alpha_shifted_down), alpha_dict(s.done().alpha_shifted_up)); },
                             "the fits over the window shifted down and up by a factor 2")
      .def_property_readonly("zero_modes", [](const Modes& s) { return s.done().zero_modes; })
      .def_property_readonly("negative_modes", [](const Modes& s) { return s.done().negative_modes; })
      .def_property_readonly("matrix_norm", [](const Modes& s) { return s.done().matrix_norm; }, "||D||_inf")
      .def_property_readonly("omega_0", [](const Modes& s) { return s.done().omega_0; }, "the unit of the alpha grid")
      .def_property_readonly("dofs", [](const Modes& s) { return s.done().dofs; })
      .def_property_readonly("rattlers", [](const Modes& s) { return s.done().rattlers; })
      .def_property_readonly("particles", [](const Modes& s) { return copy(s.done().rows_particle); },
                             "frame index of each block row")
      .def_property_readonly("warnings", [](const Modes& s) { return s.done().warnings; })
      .def_property_readonly("diagnostics", [](const Modes& s) { return to_python(modes_json(s.done()).dump()); },
                             "the frame's entry of `jamvib modes`'s JSON summary (counts, alpha, accuracy: "
                             "residuals, factorisations, timings, warnings) as a dict");
}

}  // namespace jamvib::python
