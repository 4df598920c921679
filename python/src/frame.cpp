// jamvib.Frame and jamvib.read_dump: the analyzer's frames (io/frames.hpp), read from dumps by
// the library's readers or built from numpy arrays and checked by the same check_frame.

#include <memory>

#include "bindings.hpp"
#include "jamvib/analyzer/errors.hpp"

namespace jamvib::python {

namespace {

using FramePtr = std::shared_ptr<Frame>;
constexpr const char* kArrays = "arrays";  // Frame::source of a frame built from numpy arrays

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) text += (d ? ", " : "") + std::to_string(array.shape(d));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

[[noreturn]] void refuse(const std::string& source, const std::string& what) { throw InputError(source, 0, what); }

template <typename T>
py::array_t<T, py::array::c_style | py::array::forcecast> as_array(const py::object& value, const char* name,
                                                                  const std::string& source) {
  // ensure() gives a null array (its error cleared) when numpy cannot convert the value.
  auto array = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array) refuse(source, std::string(name) + " must be an array of numbers");
  return array;
}

FramePtr frame_from_arrays(const py::object& box_given, const py::object& positions_given, const py::object& radii_given,
                           const py::object& types_given, const py::object& ids_given, const py::object& boundary,
                           std::int64_t timestep, const py::object& masses_given, const py::object& velocities_given,
                           const std::string& source) {
  auto frame = std::make_shared<Frame>();
  frame->source = source;
  frame->timestep = timestep;
  frame->time = std::nan("");
  const auto positions = as_array<double>(positions_given, "positions", source);
  if (positions.ndim() != 2 || (positions.shape(1) != 2 && positions.shape(1) != 3))
    refuse(source, "positions must be an (N, 2) or (N, 3) array, got shape " + shape_text(positions));
  const std::size_t atoms = static_cast<std::size_t>(positions.shape(0));
  const int dimension = static_cast<int>(positions.shape(1));
  frame->dimension = dimension;
  // An axis the frame does not have (z in 2d) gets a unit periodic box around 0, as a 2d dump's.
  frame->box.lo = {0.0, 0.0, -0.5};
  frame->box.length = {1.0, 1.0, 1.0};
  frame->box_hi = {std::nan(""), std::nan(""), std::nan("")};
  const auto box = as_array<double>(box_given, "box", source);
  const bool bounds = box.ndim() == 2 && box.shape(0) == dimension && box.shape(1) == 2;
  const bool lengths = box.ndim() == 1 && box.shape(0) == dimension;
  if (!bounds && !lengths)
    refuse(source, "box must be " + std::to_string(dimension) + " lengths or a (" + std::to_string(dimension) +
           ", 2) array of [lo, hi] per axis (the positions are " + std::to_string(dimension) + "d), got shape " +
           shape_text(box));
  for (int d = 0; d < dimension; ++d) {
    const double lo = bounds ? box.at(d, 0) : 0.0, hi = bounds ? box.at(d, 1) : box.at(d);
    frame->box.lo[d] = lo;
    frame->box.length[d] = hi - lo;  // as the dump reader computes it
    frame->box_hi[d] = hi;
  }
  std::vector<std::string> letters;
  if (py::isinstance<py::str>(boundary))
    letters.assign(dimension, boundary.cast<std::string>());
  else
    letters = boundary.cast<std::vector<std::string>>();
  if (letters.size() != static_cast<std::size_t>(dimension))
    refuse(source, "boundary must be one string (every axis) or " + std::to_string(dimension) + " strings such as 'pp'");
  for (int d = 0; d < dimension; ++d) {
    const std::string& b = letters[d];
    if (b.size() != 2 || (b == "pp") != (b[0] == 'p' || b[1] == 'p') || b.find_first_not_of("pfsm") != std::string::npos)
      refuse(source, "boundary '" + b + "' is not a LAMMPS boundary of one axis (pp, ff, fs, sm, ...)");
    frame->boundary[d] = b;
    frame->box.periodic[d] = b == "pp";
  }
  frame->positions.resize(atoms, {0.0, 0.0, 0.0});
  for (std::size_t k = 0; k < atoms; ++k)
    for (int d = 0; d < dimension; ++d) frame->positions[k][d] = positions.at(k, d);
  const auto per_atom = [&](const py::object& given, const char* name, auto tag) {
    using T = decltype(tag);
    const auto array = as_array<T>(given, name, source);
    if (array.ndim() != 1 || static_cast<std::size_t>(array.shape(0)) != atoms)
      refuse(source, std::string(name) + " must have one value per atom: shape (" + std::to_string(atoms) + ",), got " +
             shape_text(array));
    return std::vector<T>(array.data(), array.data() + atoms);
  };
  frame->radii = per_atom(radii_given, "radii", double());
  if (types_given.is_none())
    frame->types.assign(atoms, 1);
  else
    frame->types = per_atom(types_given, "types", int());
  if (ids_given.is_none()) {
    frame->ids.resize(atoms);
    for (std::size_t k = 0; k < atoms; ++k) frame->ids[k] = static_cast<std::int64_t>(k + 1);
  } else {
    frame->ids = per_atom(ids_given, "ids", std::int64_t());
  }
  if (!masses_given.is_none()) frame->masses = per_atom(masses_given, "masses", double());
  if (!velocities_given.is_none()) {
    const auto velocities = as_array<double>(velocities_given, "velocities", source);
    if (velocities.ndim() != 2 || static_cast<std::size_t>(velocities.shape(0)) != atoms ||
        velocities.shape(1) != dimension)
      refuse(source, "velocities must have the shape of positions, (" + std::to_string(atoms) + ", " +
             std::to_string(dimension) + "), got " + shape_text(velocities));
    frame->velocities.resize(atoms, {0.0, 0.0, 0.0});
    for (std::size_t k = 0; k < atoms; ++k)
      for (int d = 0; d < dimension; ++d) frame->velocities[k][d] = velocities.at(k, d);
  }
  check_frame(*frame);
  return frame;
}

// read_dump's iterator: one FrameStream, a frame at a time (memory O(N)).
class DumpReader {
 public:
  DumpReader(const std::vector<std::string>& patterns, int dimension)
      : stream_(std::make_unique<FrameStream>(patterns, ReadOptions{dimension, {}})) {}
  FramePtr next() {
    auto frame = std::make_shared<Frame>();
    bool more = false;
    {
      py::gil_scoped_release released;
      more = stream_->next(*frame);
    }
    if (!more) throw py::stop_iteration();
    return frame;
  }
  const FrameStream& stream() const { return *stream_; }

 private:
  std::unique_ptr<FrameStream> stream_;
};

py::array_t<double> vectors_view(const std::vector<std::array<double, 3>>& values, int dimension, py::handle owner) {
  return view<double>(values.empty() ? nullptr : values.front().data(),
                      {static_cast<py::ssize_t>(values.size()), dimension},
                      {static_cast<py::ssize_t>(sizeof(std::array<double, 3>)), sizeof(double)}, owner);
}

}  // namespace

void bind_frames(py::module_& module) {
  py::class_<Frame, FramePtr>(module, "Frame", R"doc(
One configuration: box, positions, radii, types and ids (the analyzer's Frame).

Frame(box, positions, radii, types=None, ids=None, boundary="pp", timestep=0,
      masses=None, velocities=None, source="arrays")

box         d lengths (lower bounds 0) or a (d, 2) array of [lo, hi] per axis
positions   (N, d) array, d = 2 or 3
radii       (N,) positive radii
types       (N,) LAMMPS atom types (default all 1)
ids         (N,) unique atom ids >= 0 (default 1..N)
boundary    LAMMPS boundary letters of one axis for all ("pp" periodic, "ff", "fm", ...)
            or one string per axis
source      what the frame is named in error messages
Raises jamvib.InputError for a wrong shape, a non-finite coordinate, a radius <= 0,
a box length <= 0, a repeated id.

Array properties are read-only views of the frame's memory (no copy) where the layout
allows (positions: strided view of N x 3 storage).)doc")
      .def(py::init(&frame_from_arrays), py::arg("box"), py::arg("positions"), py::arg("radii"),
           py::arg("types") = py::none(), py::arg("ids") = py::none(), py::arg("boundary") = "pp",
           py::arg("timestep") = 0, py::arg("masses") = py::none(), py::arg("velocities") = py::none(),
           py::arg("source") = kArrays)
      .def("__len__", &Frame::size)
      .def_property_readonly("dimension", [](const Frame& f) { return f.dimension; }, "2 or 3")
      .def_property_readonly("timestep", [](const Frame& f) { return f.timestep; })
      .def_property_readonly("time", [](const Frame& f) { return f.time; }, "NaN unless the dump has ITEM: TIME")
      .def_property_readonly("source", [](const Frame& f) { return f.source; }, "the dump file, or 'arrays'")
      .def_property_readonly(
          "positions", [](py::object self) { const Frame& f = self.cast<const Frame&>(); return vectors_view(f.positions, f.dimension, self); },
          "(N, d) positions (view)")
      .def_property_readonly(
          "radii", [](py::object self) { const Frame& f = self.cast<const Frame&>(); return view<double>(f.radii.data(), {static_cast<py::ssize_t>(f.size())}, {sizeof(double)}, self); },
          "(N,) radii (view)")
      .def_property_readonly(
          "ids", [](py::object self) { const Frame& f = self.cast<const Frame&>(); return view<std::int64_t>(f.ids.data(), {static_cast<py::ssize_t>(f.size())}, {sizeof(std::int64_t)}, self); },
          "(N,) atom ids (view)")
      .def_property_readonly(
          "types", [](py::object self) { const Frame& f = self.cast<const Frame&>(); return view<int>(f.types.data(), {static_cast<py::ssize_t>(f.size())}, {sizeof(int)}, self); },
          "(N,) atom types (view)")
      .def_property_readonly(
          "masses", [](py::object self) -> py::object { const Frame& f = self.cast<const Frame&>(); if (f.masses.empty()) return py::none(); return view<double>(f.masses.data(), {static_cast<py::ssize_t>(f.size())}, {sizeof(double)}, self); },
          "(N,) masses (view), None when the frame has none")
      .def_property_readonly(
          "velocities", [](py::object self) -> py::object { const Frame& f = self.cast<const Frame&>(); if (f.velocities.empty()) return py::none(); return vectors_view(f.velocities, f.dimension, self); },
          "(N, d) velocities (view), None when the frame has none")
      .def_property_readonly(
          "box",
          [](const Frame& f) {
            py::array_t<double> box({f.dimension, 2});
            for (int d = 0; d < f.dimension; ++d) {
              box.mutable_at(d, 0) = f.box.lo[d];
              box.mutable_at(d, 1) = std::isnan(f.box_hi[d]) ? f.box.lo[d] + f.box.length[d] : f.box_hi[d];
            }
            return box;
          },
          "(d, 2) array of [lo, hi] per axis (hi as the dump wrote it)")
      .def_property_readonly(
          "box_lengths", [](const Frame& f) { return copy(std::vector<double>(f.box.length.begin(), f.box.length.begin() + f.dimension)); },
          "(d,) box lengths")
      .def_property_readonly(
          "boundary", [](const Frame& f) { return std::vector<std::string>(f.boundary.begin(), f.boundary.begin() + f.dimension); },
          "LAMMPS boundary letters per axis")
      .def_property_readonly("packing_fraction", &Frame::packing_fraction, "phi: particle area (volume) over the box's")
      .def("__repr__", [](const Frame& f) {
        return "<jamvib.Frame " + std::to_string(f.dimension) + "d, " + std::to_string(f.size()) + " atoms, timestep " +
               std::to_string(f.timestep) + " from " + f.source + ">";
      });

  py::class_<DumpReader>(module, "DumpReader", "Frames of LAMMPS dumps in timestep order (iterator; see read_dump).")
      .def("__iter__", [](DumpReader& reader) -> DumpReader& { return reader; })
      .def("__next__", &DumpReader::next)
      .def_property_readonly("files", [](const DumpReader& r) { return r.stream().files(); })
      .def_property_readonly("precision_warning", [](const DumpReader& r) { return r.stream().precision_warning(); },
                             "'' or the warning that coordinates carry too few digits");

  module.def(
      "read_dump",
      [](const py::object& paths, int dimension) {
        std::vector<std::string> patterns;
        if (py::isinstance<py::str>(paths) || py::hasattr(paths, "__fspath__"))
          patterns.push_back(py::str(py::module_::import("os").attr("fspath")(paths)));
        else
          for (const py::handle path : paths) patterns.push_back(py::str(py::module_::import("os").attr("fspath")(path)));
        return DumpReader(patterns, dimension);
      },
      py::arg("paths"), py::arg("dimension") = 0, R"doc(
Frames of LAMMPS dumps (text, gzip or binary, told apart by content), read by the
analyzer's readers: an iterator of jamvib.Frame in timestep order.

paths      a path, a glob, or a list of them
dimension  0: 2d when every z is equal, else 3d; or 2 or 3
Raises jamvib.InputError naming file and line for a bad dump.)doc");
}

}  // namespace jamvib::python
