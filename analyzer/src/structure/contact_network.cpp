#include "jamvib/analyzer/structure/contact_network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/core/contacts/contact_search.hpp"

namespace jamvib {

const std::vector<std::string>& contact_law_names() {
  static const std::vector<std::string> names{"hooke", "hertz", "hertz/material"};
  return names;
}

core::ContactLaw contact_law(const ContactLawRequest& request,
                             const std::function<std::string(const std::string&)>& spelled) {
  const std::string& name = request.name;
  const std::string law = spelled("law") + " " + name;
  const std::string youngs = spelled("youngs_modulus"), poisson = spelled("poisson_ratio");
  const auto& names = contact_law_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw UsageError(spelled("law") + " must be hooke, hertz or hertz/material, got '" + name + "'");
  const bool material = name == "hertz/material";
  if (material && request.kn) throw UsageError(law + " takes " + youngs + " and " + poisson + ", not " + spelled("kn"));
  if (material && !(request.youngs_modulus && request.poisson_ratio))
    throw UsageError(law + " needs " + youngs + " E and " + poisson + " nu");
  if (!material && (request.youngs_modulus || request.poisson_ratio))
    throw UsageError(youngs + " and " + poisson + " apply to " + spelled("law") + " hertz/material only (the law is " +
                     name + ")");
  const double kn = request.kn ? *request.kn : core::ContactLaw().normal_stiffness();
  try {
    return material         ? core::ContactLaw::hertz_material(*request.youngs_modulus, *request.poisson_ratio)
           : name == "hertz" ? core::ContactLaw::hertz(kn)
                             : core::ContactLaw::hooke(kn);
  } catch (const std::invalid_argument& error) {
    throw UsageError(std::string(error.what()) + " (" + law + ")");
  }
}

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

void ContactModel::refuse_overflow(const Frame& frame, const std::string& quantity, double value, double limit,
                                   double unit_value) const {
  char message[512];
  std::snprintf(message, sizeof message,
                "%s, timestep %lld: the %s is %g, beyond %g, what double precision holds here: k_n = %g is too stiff "
                "for this frame (forces, energies and stiffnesses scale with k_n; k_n up to about %.2g keeps it within); "
                "give a smaller --kn (hertz/material: --youngs-modulus), i.e. other units",
                frame.source.c_str(), static_cast<long long>(frame.timestep), quantity.c_str(), value, limit,
                law.normal_stiffness(), limit / std::abs(unit_value));
  throw NumericalError(message);
}

std::vector<std::string> ContactModel::columns() const {
  std::vector<std::string> names;
  for (const auto& fix : wall_fixes)
    for (int column : {1, 5, 6, 7}) names.push_back("f_" + fix + "[" + std::to_string(column) + "]");
  return names;
}

namespace {

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// Two planes are one when they lie on one axis within the rounding of the box's coordinates.
bool same_plane(int axis, double a, double b, const Frame& frame) {
  const double scale = std::max({frame.box.length[axis], std::abs(frame.box.lo[axis]), std::abs(a)});
  return std::abs(a - b) <= 1e-12 * scale;
}

// The flat walls of the model in this frame, checked: each along a non-periodic axis of
// the frame's dimension, at a box bound that is a wall (boundary f, not a shrink-wrapped
// bound that follows the atoms), and none given twice.
template <int Dim>
std::vector<core::FlatWall> flat_walls(const Frame& frame, const ContactModel& model, const std::string& where) {
  std::vector<core::FlatWall> flat;
  for (const WallPlane& wall : model.walls) {
    if (wall.axis >= Dim) throw OptionError("wall", "a wall", "'" + wall.text() + "' is along z, but the frame is 2d");
    if (frame.box.periodic[wall.axis])
      throw InputError(frame.source, 0, where + "the wall '" + wall.text() + "' is across a periodic axis (boundary p): "
                                                "particles interact through it");
    const char letter = frame.boundary[wall.axis][wall.at == WallPlane::At::Upper ? 1 : 0];
    if (wall.at != WallPlane::At::Position && letter != 'f')
      throw InputError(frame.source, 0, where + "the box bound of '" + wall.text() + "' is shrink-wrapped (boundary " +
                                                std::string(1, letter) +
                                                "): it follows the atoms, it is not a wall; give the wall's position (" +
                                                std::string(1, "xyz"[wall.axis]) + "=...)");
    const double length = frame.box.length[wall.axis], lower = frame.box.lo[wall.axis], upper = lower + length;
    const core::FlatWall plane{wall.axis, wall.at == WallPlane::At::Lower   ? lower
                                          : wall.at == WallPlane::At::Upper ? upper
                                                                            : wall.position};
    // A plane farther than a box length outside the box touches no particle of it, and at
    // such a distance the squared separations of the contact test can overflow.
    if (!(plane.position >= lower - length && plane.position <= upper + length))
      throw OptionError("wall", "a wall", "'" + wall.text() + "' lies more than a box length (" + number_text(length) +
                                              ") outside the box [" + number_text(lower) + ", " + number_text(upper) +
                                              "] along " + std::string(1, "xyz"[wall.axis]) + ": no particle touches it");
    for (const core::FlatWall& earlier : flat)
      if (earlier.axis == plane.axis && same_plane(plane.axis, earlier.position, plane.position, frame))
        throw OptionError("wall", "a wall", "'" + wall.text() + "' is a wall given twice (its contacts would count twice)");
    flat.push_back(plane);
  }
  return flat;
}


// The contact of atom i with the wall of fix `fix` (columns from `base`), if its flag says
// so. The fix's flag decides (LAMMPS tested the unrounded distance against r, with no
// skin); the wall point gives the normal and the overlap. The point was computed by LAMMPS
// from wrapped coordinates: against unwrapped (xu) or scaled (xs) ones its separation
// along the wall carries a rounding of a few ulps of the box length, which is removed, so
// that a plane wall's normal lies exactly along its axis. Walls are planes normal to an
// axis (fix wall/gran xplane/yplane/zplane, flat faces of a region); a contact whose normal
// is not along an axis (a cylinder, a sphere, a tilted plane) is refused.
template <int Dim>
void add_fix_contact(const Frame& frame, const ContactModel& model, std::size_t fix, int wall,
                     const core::Box<Dim>& box, const core::Vector<Dim>& x, int i, const std::string& where,
                     double skin, const std::vector<core::FlatWall>& flat, std::vector<core::FlatWall>& touched,
                     core::ContactGraph<Dim>& walls) {
  const std::string& id = model.wall_fixes[fix];
  const std::size_t base = 4 * fix;
  const double flag = frame.columns[base][i];
  if (flag == 0.0) return;
  const std::string atom = where + "atom " + std::to_string(frame.ids[i]) + ": ";
  if (flag != 1.0)
    throw InputError(frame.source, 0, atom + "f_" + id + "[1] is " + number_text(flag) +
                                          ", expected 0 or 1 (fix wall/gran's contact flag)");
  core::Vector<Dim> point;
  for (int d = 0; d < Dim; ++d) point[d] = frame.columns[base + 1 + d][i];
  core::Vector<Dim> separation = box.minimum_image(point - x);
  const double radius = frame.radii[i];
  for (int d = 0; d < Dim; ++d)
    if (std::abs(separation[d]) <= 1e-12 * std::max(box.length[d], std::abs(x[d]))) separation[d] = 0.0;
  int along = 0;
  for (int d = 0; d < Dim; ++d) along += separation[d] != 0.0 ? 1 : 0;
  const double distance = separation.norm();
  // LAMMPS flags a contact closer than r to the centre (no skin); a point farther than
  // r + the contact skin, beyond the coordinates' rounding, is not this atom's contact.
  const double reach = radius + skin + 1e-12 * std::max(box.length.maxCoeff(), x.cwiseAbs().maxCoeff());
  if (along == 0 || distance > reach)
    throw InputError(frame.source, 0, atom + "fix " + id + " flags a wall contact, but its wall point (f_" + id +
                                          "[5..7]) is " + number_text(distance) + " from the centre of an atom of radius " +
                                          number_text(radius) + (skin > 0.0 ? " (contact skin " + number_text(skin) + ")" : "") +
                                          ": expected at most the radius");
  if (along > 1)
    throw InputError(frame.source, 0, atom + "the wall of fix " + id + " is not a plane normal to an axis (its contact "
                                          "normal has " + std::to_string(along) + " components): jamvib takes walls "
                                          "as such planes (xplane, yplane, zplane)");
  int axis = 0;
  for (int d = 0; d < Dim; ++d)
    if (separation[d] != 0.0) axis = d;
  const core::FlatWall plane{axis, x[axis] + separation[axis]};
  const auto twice = [&](const std::string& other) {
    throw OptionError("wall-fix", "a wall",
                      id + ": the wall it flags at " + std::string(1, "xyz"[axis]) + " = " + number_text(plane.position) +
                          " (atom " + std::to_string(frame.ids[i]) + ", timestep " + std::to_string(frame.timestep) +
                          ") is also " + other + ": its contacts would count twice");
  };
  for (std::size_t w = 0; w < flat.size(); ++w)
    if (flat[w].axis == axis && same_plane(axis, flat[w].position, plane.position, frame))
      twice("the wall '" + model.walls[w].text() + "'");
  for (const core::FlatWall& earlier : touched)
    if (earlier.axis == axis && same_plane(axis, earlier.position, plane.position, frame))
      twice("the wall of an earlier wall fix");
  touched.push_back(plane);
  walls.add(i, wall, separation, distance, radius - distance);
}

}  // namespace

template <int Dim>
ContactNetwork<Dim> contact_network(const Frame& frame, const ContactModel& model, double skin) {
  const int n = static_cast<int>(frame.size());
  const core::Box<Dim> box = frame.box_of_dimension<Dim>();
  const std::vector<core::Vector<Dim>> x = frame.positions_of_dimension<Dim>();
  const std::string where = "timestep " + std::to_string(frame.timestep) + ": ";
  const std::vector<core::FlatWall> flat = flat_walls<Dim>(frame, model, where);
  if (frame.columns.size() < 4 * model.wall_fixes.size())
    throw InputError(frame.source, 0, where + "the columns of the wall fixes were not read");
  ContactNetwork<Dim> network;
  network.walls.reset(n);
  try {
    core::find_contacts(x, frame.radii, box, skin, network.pairs);
    std::vector<core::FlatWall> touched;  // the planes of atom i's fix contacts so far
    for (int i = 0; i < n; ++i) {
      core::add_flat_wall_contacts(network.walls, i, x[i], frame.radii[i], flat, skin);
      touched.clear();
      for (std::size_t f = 0; f < model.wall_fixes.size(); ++f)
        add_fix_contact(frame, model, f, static_cast<int>(flat.size() + f), box, x[i], i, where, skin, flat, touched,
                        network.walls);
    }
  } catch (const std::invalid_argument& error) {
    throw InputError(frame.source, 0, where + error.what());
  }
  network.walls.finalize();
  network.wall_counts = core::wall_contact_counts(network.walls);
  return network;
}

template ContactNetwork<2> contact_network<2>(const Frame&, const ContactModel&, double);
template ContactNetwork<3> contact_network<3>(const Frame&, const ContactModel&, double);

}  // namespace jamvib
