#include "jamvib/analyzer/contact_network.hpp"

#include <cmath>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/contact_search.hpp"

namespace jamvib {

WallPlane WallPlane::parse(const std::string& text) {
  const auto refuse = [&]() -> WallPlane {
    throw OptionError("wall", "a wall", "'" + text + "' is not AXISlo, AXIShi or AXIS=POSITION (AXIS x, y or z)");
  };
  if (text.size() < 2 || (text[0] != 'x' && text[0] != 'y' && text[0] != 'z')) return refuse();
  WallPlane wall;
  wall.axis = text[0] - 'x';
  const std::string rest = text.substr(1);
  if (rest == "lo") {
    wall.at = At::Lower;
  } else if (rest == "hi") {
    wall.at = At::Upper;
  } else if (rest[0] == '=') {
    std::size_t used = 0;
    try {
      wall.position = std::stod(rest.substr(1), &used);
    } catch (const std::logic_error&) {
      return refuse();
    }
    if (used + 1 != rest.size() || !std::isfinite(wall.position)) return refuse();
  } else {
    return refuse();
  }
  return wall;
}

std::string WallPlane::text() const {
  const std::string axis_name(1, "xyz"[axis]);
  if (at == At::Lower) return axis_name + "lo";
  if (at == At::Upper) return axis_name + "hi";
  char number[40];
  std::snprintf(number, sizeof number, "%.17g", position);
  return axis_name + "=" + number;
}

std::vector<std::string> ContactModel::columns() const {
  std::vector<std::string> names;
  for (const auto& fix : wall_fixes)
    for (int column : {1, 5, 6, 7}) names.push_back("f_" + fix + "[" + std::to_string(column) + "]");
  return names;
}

template <int Dim>
ContactNetwork<Dim> contact_network(const Frame& frame, const ContactModel& model, double skin) {
  const int n = static_cast<int>(frame.size());
  const core::Box<Dim> box = frame.box_of_dimension<Dim>();
  const std::vector<core::Vector<Dim>> x = frame.positions_of_dimension<Dim>();
  const std::string where = "timestep " + std::to_string(frame.timestep) + ": ";
  ContactNetwork<Dim> network;
  std::vector<core::FlatWall> flat;
  for (const WallPlane& wall : model.walls) {
    if (wall.axis >= Dim)
      throw OptionError("wall", "a wall", "'" + wall.text() + "' is along z, but the frame is 2d");
    if (box.periodic[wall.axis])
      throw InputError(frame.source, 0, where + "the wall '" + wall.text() + "' is across a periodic axis (boundary p): "
                                                "particles interact through it");
    const double lower = box.lo[wall.axis], upper = box.lo[wall.axis] + box.length[wall.axis];
    flat.push_back({wall.axis, wall.at == WallPlane::At::Lower   ? lower
                               : wall.at == WallPlane::At::Upper ? upper
                                                                 : wall.position});
  }
  try {
    core::find_contacts(x, frame.radii, box, skin, network.pairs);
    core::find_wall_contacts(x, frame.radii, flat, skin, network.walls);
  } catch (const std::invalid_argument& error) {
    throw InputError(frame.source, 0, where + error.what());
  }
  if (!model.wall_fixes.empty()) {
    // Rebuilt with the fixes' contacts after the planes' (the graph groups them by particle).
    core::ContactGraph<Dim> all(n);
    for (int i = 0; i < n; ++i)
      for (auto c = network.walls.begin(i); c != network.walls.end(i); ++c)
        all.add(i, c->neighbor, c->normal * c->distance, c->distance, c->overlap);
    for (std::size_t f = 0; f < model.wall_fixes.size(); ++f) {
      const std::size_t base = 4 * f;
      if (frame.columns.size() < base + 4)
        throw InputError(frame.source, 0, where + "the columns of fix " + model.wall_fixes[f] + " were not read");
      const auto& touching = frame.columns[base];
      for (int i = 0; i < n; ++i) {
        if (touching[i] == 0.0) continue;
        if (touching[i] != 1.0)
          throw InputError(frame.source, 0, where + "atom " + std::to_string(frame.ids[i]) + ": f_" +
                                                model.wall_fixes[f] + "[1] is " + std::to_string(touching[i]) +
                                                ", expected 0 or 1 (fix wall/gran's contact flag)");
        core::Vector<Dim> point;
        for (int d = 0; d < Dim; ++d) point[d] = frame.columns[base + 1 + d][i];
        const core::Vector<Dim> separation = box.minimum_image(point - x[i]);
        // The fix's flag decides (it tested the unrounded distance against r); the point
        // gives the normal and the overlap. A point beyond the diameter is no contact of
        // this atom: the columns are not what the fix wrote.
        const double distance = separation.norm();
        if (!(distance > 0.0) || distance > 2.0 * frame.radii[i])
          throw InputError(frame.source, 0, where + "atom " + std::to_string(frame.ids[i]) + ": fix " +
                                                model.wall_fixes[f] + " flags a wall contact, but its wall point (f_" +
                                                model.wall_fixes[f] + "[5..7]) is " + std::to_string(distance) +
                                                " from the centre of an atom of radius " + std::to_string(frame.radii[i]));
        all.add(i, static_cast<int>(flat.size() + f), separation, distance, frame.radii[i] - distance);
      }
    }
    all.finalize();
    network.walls = std::move(all);
  }
  network.wall_counts = core::wall_contact_counts(network.walls);
  return network;
}

template ContactNetwork<2> contact_network<2>(const Frame&, const ContactModel&, double);
template ContactNetwork<3> contact_network<3>(const Frame&, const ContactModel&, double);

}  // namespace jamvib
