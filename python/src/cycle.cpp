// jamvib.Jamming: phi_J and phi_uJ as `jamvib jamming` finds them (cycle/jamming.hpp), from the
// `jamvib structure` table the CLI reads or from the same columns as numpy arrays.

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "jamvib/analyzer/cycle/jamming.hpp"
#include "jamvib/analyzer/errors.hpp"

namespace jamvib::python {

namespace {

constexpr const char* kArrays = "arrays";  // JammingColumns::source of columns given as arrays

struct Outcome {
  JammingReport report;
  py::object summary;
};

std::vector<double> column(const py::object& given, const std::string& name) {
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(given);
  if (!array) throw InputError(kArrays, 0, "'" + name + "' must be an array of numbers");
  if (array.ndim() != 1)
    throw InputError(kArrays, 0, "'" + name + "' must be one value per frame (a 1-d array), got " +
                                     std::to_string(array.ndim()) + " dimensions");
  return std::vector<double>(array.data(), array.data() + array.shape(0));
}

double phi_or_nan(const BranchDensity& density) { return density.found ? density.phi : std::nan(""); }

struct Jamming {
  std::string on = kDefaultJammingOn;
  double bin_width = kDefaultJammingBinWidth;
  Computed<Outcome> outcome;

  explicit Jamming(const py::kwargs& kwargs) {
    Keywords keywords("Jamming", kwargs);
    keywords.get("on", on);
    keywords.get("bin_width", bin_width);
    keywords.finish();
    jamming_columns(on);  // refuses another `on` here, as the CLI does before reading
    if (!(bin_width >= 0.0)) throw OptionError("bin_width", "the packing-fraction bin width", "must be >= 0");
  }

  Jamming& compute(const py::object& table, const py::object& phi, const py::object& branch, const py::kwargs& given) {
    const std::vector<std::string> names = jamming_columns(on);
    Outcome out;
    py::object source = py::none();
    if (!table.is_none()) {
      if (!phi.is_none() || !branch.is_none() || given.size() > 0)
        throw UsageError("Jamming.compute: give a table or its columns as arrays, not both");
      const std::string path = py::str(py::module_::import("os").attr("fspath")(table));
      out.report = without_gil([&] { return jamming_from_table(path, on, bin_width); });
      source = py::str(path);
    } else {
      if (phi.is_none() || branch.is_none())
        throw UsageError("Jamming.compute needs a table (the CSV of `jamvib structure`), or phi=, branch= and the "
                         "columns of on='" + on + "' as arrays");
      JammingColumns columns;
      columns.source = kArrays;
      columns.phi = column(phi, "phi");
      if (py::isinstance<py::str>(branch)) throw InputError(kArrays, 0, "'branch' must be one name per frame, not one string");
      for (const py::handle name : branch) columns.branch.push_back(py::str(name));
      std::string missing, accepted;
      for (const std::string& name : names) {
        accepted += (accepted.empty() ? "" : ", ") + name;
        if (!given.contains(name.c_str()) || given[name.c_str()].is_none()) {
          missing += (missing.empty() ? "" : ", ") + name;
          continue;
        }
        columns.values.push_back(column(given[name.c_str()], name));
      }
      for (const auto& item : given) {
        const std::string name = py::str(item.first);
        if (std::find(names.begin(), names.end(), name) == names.end())
          throw UsageError("Jamming.compute: on='" + on + "' reads the columns phi, branch, " + accepted +
                           "; got the unknown column " + name);
      }
      if (!missing.empty())
        throw UsageError("Jamming.compute: on='" + on + "' needs the column(s) " + missing + " besides phi and branch");
      out.report = jamming_from_columns(columns, on, bin_width);
    }
    nlohmann::json summary = jamming_json(out.report);
    summary["table"] = nullptr;
    out.summary = to_python(summary.dump());
    out.summary["table"] = source;
    outcome.set(std::move(out));
    return *this;
  }
  const Outcome& done() const { return outcome.get(); }
};

}  // namespace

void bind_cycle(py::module_& module) {
  py::class_<Jamming>(module, "Jamming", R"doc(
phi_J (compression) and phi_uJ (decompression) of a cycle, as `jamvib jamming` finds them:
the peak of dn/dphi by the five-point stencil on the rigid or contact fractions of each
species, or the pressure of quenched frames extrapolated to 0.

Jamming(on=None, bin_width=None).compute(table)                    # the CSV of `jamvib structure`
Jamming(on=None, bin_width=None).compute(phi=..., branch=..., **columns)  # the same columns as arrays

on         'rigid' (default: rigid_L, rigid_S), 'contact' (n_L, n_S) or 'pressure' (pressure)
bin_width  average frames in phi bins of this width first (default 0.002; 0: none)
phi        (F,) packing fraction per frame; branch: (F,) 'compression' or 'decompression'
columns    the columns `on` reads, by their names in the table, (F,) each
Raises jamvib.InputError for columns of unequal lengths, a value that is not finite, another
branch name or a branch with too few frames; jamvib.OptionError for a bad on or bin_width.)doc")
      .def(py::init<const py::kwargs&>())
      .def("compute", &Jamming::compute, py::arg("table") = py::none(), py::kw_only(), py::arg("phi") = py::none(),
           py::arg("branch") = py::none(), py::return_value_policy::reference_internal,
           "Finds phi_J and phi_uJ in a table (a path) or in arrays; returns self.")
      .def_property_readonly("phi_J", [](const Jamming& s) { return phi_or_nan(s.done().report.jamming); },
                             "the jamming density (compression branch); NaN when no transition was found")
      .def_property_readonly("phi_uJ", [](const Jamming& s) { return phi_or_nan(s.done().report.unjamming); },
                             "the unjamming density (decompression branch); NaN when no transition was found")
      .def_property_readonly("phi_J_uncertainty", [](const Jamming& s) { return s.done().report.jamming.uncertainty; })
      .def_property_readonly("phi_uJ_uncertainty", [](const Jamming& s) { return s.done().report.unjamming.uncertainty; })
      .def_property_readonly("jamming", [](const Jamming& s) { return s.done().summary["phi_J"]; },
                             "the CLI's phi_J entry: phi, uncertainty, half_rise_phi, large and small (phi, peak_slope, "
                             "grid_spacing; None when not found)")
      .def_property_readonly("unjamming", [](const Jamming& s) { return s.done().summary["phi_uJ"]; },
                             "the CLI's phi_uJ entry, as jamming")
      .def_property_readonly("on", [](const Jamming& s) { return s.done().report.on; })
      .def_property_readonly("detected_on", [](const Jamming& s) { return s.done().summary["detected_on"]; })
      .def_property_readonly("bin_width", [](const Jamming& s) { return s.done().report.bin_width; },
                             "the bin width used (0 for on='pressure', which does not bin)")
      .def_property_readonly("summary", [](const Jamming& s) { return s.done().summary; },
                             "what `jamvib jamming` prints, as a dict (table: the path, or None for arrays)");
}

}  // namespace jamvib::python
