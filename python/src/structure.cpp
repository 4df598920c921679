// jamvib.Contacts, jamvib.ContactOrder and jamvib.Nonaffine: analyse_structure (the same call
// as `jamvib structure`, per atom as its --dump) and analyse_nonaffine (as `jamvib chi`).

#include <memory>

#include "bindings.hpp"
#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/structure/nonaffine.hpp"
#include "jamvib/analyzer/structure/structure.hpp"
#include "jamvib/analyzer/structure/structure_factor.hpp"

namespace jamvib::python {

namespace {

using FramePtr = std::shared_ptr<Frame>;

// What one analyse_structure leaves: the frame's row, its per-atom values, its contact pairs.
struct StructureOutcome {
  StructureResult row;
  StructurePerAtom per_atom;
  std::vector<std::array<std::int64_t, 2>> pairs;  // Contacts only
};

// What Contacts and ContactOrder share: the options of `jamvib structure` and one result.
struct StructureRun {
  StructureOptions options;
  Computed<StructureOutcome> outcome;

  StructureRun(const std::string& owner, const py::kwargs& kwargs, bool with_degree) {
    Keywords keywords(owner, kwargs);
    if (with_degree) keywords.get("degree", options.degree);
    keywords.get("zmin", options.minimum_contacts);
    keywords.get("contact_skin", options.contact_skin);
    options.contacts = contact_model(keywords);
    species(keywords, options.species);
    keywords.finish();
  }

  void compute(const FramePtr& frame, bool with_pairs) {
    if (!frame) throw UsageError("compute needs a jamvib.Frame");
    outcome.set(without_gil([&] {
      StructureOutcome out;
      out.row = analyse_structure(*frame, options, &out.per_atom);
      const auto add = [&](const auto& network) {
        for (int i = 0; i < network.pairs.owned_count(); ++i)
          for (auto contact = network.pairs.begin(i); contact != network.pairs.end(i); ++contact)
            if (contact->neighbor > i) out.pairs.push_back({i, contact->neighbor});
      };
      if (with_pairs && frame->dimension == 2) add(contact_network<2>(*frame, options.contacts, options.contact_skin));
      if (with_pairs && frame->dimension == 3) add(contact_network<3>(*frame, options.contacts, options.contact_skin));
      return out;
    }));
  }

  const StructureOutcome& done() const { return outcome.get(); }
};

py::array_t<bool> mask(const std::vector<double>& flags) {
  py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
  for (std::size_t k = 0; k < flags.size(); ++k) out.mutable_data()[k] = flags[k] != 0.0;
  return out;
}

py::dict summary_dict(const StructureResult& r) {
  const core::ContactSummary& s = r.summary;
  py::dict d;
  d["Q"] = s.q, d["Q_LL"] = s.q_ll, d["Q_SS"] = s.q_ss, d["Q_LS"] = s.q_ls, d["Q_SL"] = s.q_sl;
  d["Z_mean"] = s.z_mean, d["Z_large"] = s.z_large, d["Z_small"] = s.z_small;
  d["n_large"] = s.n_large, d["n_small"] = s.n_small, d["rigid_large"] = s.rigid_large, d["rigid_small"] = s.rigid_small;
  d["Z_rigid"] = s.z_rigid, d["contacts"] = s.contacts, d["wall_contacts"] = s.wall_contacts;
  d["isostatic_excess"] = r.isostatic_excess, d["pressure"] = r.pressure, d["energy"] = r.energy;
  d["kinetic_energy"] = r.kinetic_energy, d["phi"] = r.phi, d["particles"] = r.particles, d["timestep"] = r.timestep;
  return d;
}

class Contacts : public StructureRun {
 public:
  explicit Contacts(const py::kwargs& kwargs) : StructureRun("Contacts", kwargs, false) {}
};
class ContactOrder : public StructureRun {
 public:
  explicit ContactOrder(const py::kwargs& kwargs) : StructureRun("ContactOrder", kwargs, true) {}
};

struct Nonaffine {
  NonaffineOptions options;
  Computed<NonaffineResult> result;

  explicit Nonaffine(const py::kwargs& kwargs) {
    Keywords keywords("Nonaffine", kwargs);
    double cutoff = 0.0, radius = 0.0;
    bool contacts = false, current = false;
    keywords.get("cutoff", cutoff);
    keywords.get("radius", radius);
    keywords.get("contacts", contacts);
    keywords.get("current", current);
    keywords.get("normalize", options.normalize);
    keywords.get("min_neighbors", options.minimum_neighbors);
    species(keywords, options.species);
    keywords.finish();
    if ((cutoff > 0.0) + (radius > 0.0) + contacts > 1)
      throw UsageError("Nonaffine: give one neighbourhood: cutoff, radius or contacts");
    // As `jamvib chi`: --cutoff, --contacts, else --radius (core::kDefaultRadiusFactor).
    if (cutoff > 0.0) {
      options.neighbourhood.region = core::NeighbourRegion::Cutoff;
      options.neighbourhood.value = cutoff;
    } else if (contacts) {
      options.neighbourhood.region = core::NeighbourRegion::Contacts;
    } else if (radius > 0.0) {
      options.neighbourhood.value = radius;
    }
    options.neighbors_in_reference = !current;
  }

  Nonaffine& compute(const FramePtr& reference, const FramePtr& frame) {
    if (!reference || !frame) throw UsageError("Nonaffine.compute needs a reference frame and a frame");
    result.set(without_gil([&] { return analyse_nonaffine(*reference, *frame, options); }));
    return *this;
  }
  const NonaffineResult& done() const { return result.get(); }
};

struct StructureFactor {
  StructureFactorOptions options;
  Computed<StructureFactorResult> result;

  explicit StructureFactor(const py::kwargs& kwargs) {
    Keywords keywords("StructureFactor", kwargs);
    keywords.get("qmax", options.q_max);
    keywords.get("dq", options.bin_width);
    species(keywords, options.species);
    keywords.finish();
  }
  StructureFactor& compute(const FramePtr& frame) {
    if (!frame) throw UsageError("StructureFactor.compute needs a jamvib.Frame");
    result.set(without_gil([&] { return analyse_structure_factor(*frame, options); }));
    return *this;
  }
  const core::StructureFactor& bins() const { return result.get().bins; }
};

template <typename Class>
void bind_structure_common(py::class_<Class>& cls) {
  cls.def(
         "compute", [](Class& self, const FramePtr& frame) -> Class& {
           self.compute(frame, std::is_same_v<Class, Contacts>);
           return self;
         },
         py::arg("frame"), py::return_value_policy::reference_internal, "Analyses the frame; returns self.")
      .def_property_readonly("summary", [](const Class& self) { return summary_dict(self.done().row); },
                             "the frame's row of `jamvib structure` as a dict (Q, Z_mean, contacts, pressure, ...)")
      .def_property_readonly("rattler_mask", [](const Class& self) { return mask(self.done().per_atom.rattler); },
                             "(N,) True for a rattler (the k-core rule, contacts/rattlers.hpp)");
}

}  // namespace

void bind_structure(py::module_& module) {
  const char* contact_keywords =
      "law       'hooke' (default), 'hertz' or 'hertz/material' (as --law)\n"
      "kn        normal stiffness of hooke or hertz (default the law's, 1)\n"
      "youngs_modulus, poisson_ratio   hertz/material's E and nu\n"
      "walls     list of flat walls: 'zlo', 'yhi', 'x=1.5' (as --wall)\n"
      "zmin      rattlers have fewer contacts (default d + 1)\n"
      "contact_skin  extra distance counted as contact (default 0)\n"
      "large_types, small_types  atom types of each species (default as the CLI's)\n"
      "A keyword left out (or None) keeps the library's default.";
  py::class_<Contacts> contacts(module, "Contacts",
                                (std::string("The contact network of a frame: Z per atom, rattlers, contact count, pairs, "
                                             "pressure, per-atom stress (the numbers of `jamvib structure`).\n\n"
                                             "Contacts(**keywords).compute(frame)\n\n") + contact_keywords).c_str());
  contacts.def(py::init<const py::kwargs&>());
  bind_structure_common(contacts);
  contacts
      .def_property_readonly("coordination", [](const Contacts& self) { return copy(self.done().per_atom.contacts); },
                             "(N,) Z per atom, walls included (the dump's Coordination)")
      .def_property_readonly("contact_count", [](const Contacts& self) { return static_cast<std::int64_t>(self.done().row.summary.contacts); },
                             "contacts, each pair once, walls included")
      .def_property_readonly("wall_contact_count", [](const Contacts& self) { return static_cast<std::int64_t>(self.done().row.summary.wall_contacts); })
      .def_property_readonly(
          "pairs",
          [](const Contacts& self) {
            const auto& pairs = self.done().pairs;
            py::array_t<std::int64_t> out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
            for (std::size_t k = 0; k < pairs.size(); ++k)
              out.mutable_at(k, 0) = pairs[k][0], out.mutable_at(k, 1) = pairs[k][1];
            return out;
          },
          "(M, 2) frame indices i < j of the particle contacts")
      .def_property_readonly("pressure", [](const Contacts& self) { return self.done().row.pressure; }, "tr P / d")
      .def_property_readonly("pressure_tensor", [](const Contacts& self) { return copy(std::vector<double>(self.done().row.pressure_tensor.begin(), self.done().row.pressure_tensor.end())); },
                             "(6,) xx yy zz xy xz yz")
      .def_property_readonly("energy", [](const Contacts& self) { return self.done().row.energy; }, "elastic energy per particle")
      .def_property_readonly(
          "stress",
          [](const Contacts& self) {
            const auto& stress = self.done().per_atom.stress;
            py::array_t<double> out({static_cast<py::ssize_t>(stress.size()), py::ssize_t{6}});
            for (std::size_t k = 0; k < stress.size(); ++k)
              for (int c = 0; c < 6; ++c) out.mutable_at(k, c) = stress[k][c];
            return out;
          },
          "(N, 6) LAMMPS's stress/atom (stress x volume), xx yy zz xy xz yz");

  py::class_<ContactOrder> order(module, "ContactOrder",
                                 (std::string("The bond order Q_L of each atom over its contacts, with species partials "
                                              "([PGS] Fig. 1; as `jamvib structure --degree L`).\n\n"
                                              "ContactOrder(degree=6, **keywords).compute(frame)\n\n"
                                              "degree    L (default 6)\n") + contact_keywords).c_str());
  order.def(py::init<const py::kwargs&>());
  bind_structure_common(order);
  order.def_property_readonly("degree", [](const ContactOrder& self) { return self.options.degree; })
      .def_property_readonly("order", [](const ContactOrder& self) { return copy(self.done().per_atom.order); }, "(N,) Q_L per atom")
      .def_property_readonly("order_same", [](const ContactOrder& self) { return copy(self.done().per_atom.order_same); },
                             "(N,) Q_L over contacts with the same species")
      .def_property_readonly("order_other", [](const ContactOrder& self) { return copy(self.done().per_atom.order_other); },
                             "(N,) Q_L over contacts with the other species")
      .def_property_readonly("Q", [](const ContactOrder& self) { return self.done().row.summary.q; }, "(1/N) sum_j Q_j");

  py::class_<StructureFactor>(module, "StructureFactor", R"doc(
The partial structure factors S_LL, S_SS, S_mix and S(q) of a periodic frame per |q| bin
([PGS] Supplemental Sec. III; as `jamvib sq`, which writes the bins that hold wavevectors).

StructureFactor(**keywords).compute(frame)

qmax        largest |q| (default 20 / r_L, lowered for a large frame within the cost budget)
dq          bin width (default 0.05 / r_L)
large_types, small_types  the species)doc")
      .def(py::init<const py::kwargs&>())
      .def("compute", &StructureFactor::compute, py::arg("frame"), py::return_value_policy::reference_internal,
           "Analyses the frame; returns self.")
      .def_property_readonly("q_lo", [](const StructureFactor& s) { return copy(s.bins().q_lo); }, "bins' lower edges")
      .def_property_readonly("q_hi", [](const StructureFactor& s) { return copy(s.bins().q_hi); }, "bins' upper edges")
      .def_property_readonly("wavevectors", [](const StructureFactor& s) { return copy(s.bins().wavevectors); },
                             "wavevectors (q and -q) per bin; 0 for an empty bin, whose S is undefined")
      .def_property_readonly("s_ll", [](const StructureFactor& s) { return copy(s.bins().s_ll); })
      .def_property_readonly("s_ss", [](const StructureFactor& s) { return copy(s.bins().s_ss); })
      .def_property_readonly("s_mix", [](const StructureFactor& s) { return copy(s.bins().s_mix); })
      .def_property_readonly("s", [](const StructureFactor& s) { return copy(s.bins().s_total); }, "S(q)")
      .def_property_readonly("q_max", [](const StructureFactor& s) { return s.result.get().q_max; }, "as used")
      .def_property_readonly("bin_width", [](const StructureFactor& s) { return s.result.get().bin_width; }, "as used");

  py::class_<Nonaffine>(module, "Nonaffine", R"doc(
chi, the nonaffine displacement of each atom against a reference frame (atoms matched by
id; the same kernel as `jamvib chi` and the plugin's compute nonaffine/atom).

Nonaffine(**keywords).compute(reference, frame)

radius      neighbours closer than F (r_i + r_j) (default F of the library, 1.2)
cutoff      neighbours closer than this distance instead
contacts    True: the contacts are the neighbours
current     True: choose neighbours in the current frame, not the reference
normalize   True: divide chi by the number of neighbours
min_neighbors  fewest neighbours for a fit (default d)
large_types, small_types  the species)doc")
      .def(py::init<const py::kwargs&>())
      .def("compute", &Nonaffine::compute, py::arg("reference"), py::arg("frame"), py::return_value_policy::reference_internal,
           "Analyses the frame against the reference; returns self.")
      .def_property_readonly("chi", [](const Nonaffine& self) { return copy(self.done().chi); }, "(N,) chi per atom (0 when invalid)")
      .def_property_readonly("total", [](const Nonaffine& self) { return self.done().total; }, "X = sum chi")
      .def_property_readonly("large", [](const Nonaffine& self) { return self.done().large; }, "X over the large species")
      .def_property_readonly("small", [](const Nonaffine& self) { return self.done().small; }, "X over the small species")
      .def_property_readonly("mean", [](const Nonaffine& self) { return self.done().mean; })
      .def_property_readonly("invalid", [](const Nonaffine& self) { return self.done().invalid; },
                             "atoms with too few neighbours for a fit");
}

}  // namespace jamvib::python
