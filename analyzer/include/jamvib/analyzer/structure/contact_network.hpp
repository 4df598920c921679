#pragma once
// How the analyses find a frame's contacts and what the contacts carry: the contact law
// (core/contact_law.hpp) and the walls, from the command line (flat planes) or from the
// per-atom contacts a LAMMPS fix wall/gran ... contacts wrote into the dump. Structure and
// the dynamical matrix build their network here, so both count the same contacts.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/core/contacts/contact_graph.hpp"
#include "jamvib/core/contacts/contact_law.hpp"
#include "jamvib/core/contacts/walls.hpp"

namespace jamvib {

// A flat wall x_axis = position, or at the frame's box bound along the axis (LAMMPS's
// fix wall/gran ... zplane 0.0 NULL in a box whose lower z bound is the wall).
struct WallPlane {
  enum class At { Lower, Upper, Position };
  int axis = 0;
  At at = At::Position;
  double position = 0.0;

  // "zlo", "yhi", "x=1.5"; throws OptionError("wall", ...) otherwise.
  static WallPlane parse(const std::string& text);
  std::string text() const;
};

// A contact law by its name and parameters, as the CLI's --law and Python's law= give it:
// "hooke" (the default), "hertz" with k_n (the law's own default when not given), or
// "hertz/material" with Young's modulus and Poisson's ratio. contact_law() checks them
// together and throws UsageError naming them as `spelled` spells the library's names
// ("law", "kn", "youngs_modulus", "poisson_ratio"): the CLI's flags, Python's keywords.
struct ContactLawRequest {
  std::string name = "hooke";
  std::optional<double> kn, youngs_modulus, poisson_ratio;
};
const std::vector<std::string>& contact_law_names();
core::ContactLaw contact_law(const ContactLawRequest& request,
                             const std::function<std::string(const std::string&)>& spelled);

struct ContactModel {
  core::ContactLaw law;
  std::vector<WallPlane> walls;
  // IDs of fixes wall/gran or wall/gran/region with the `contacts` keyword whose per-atom
  // columns f_ID[1] (in contact) and f_ID[5..7] (the wall point nearest the centre) the
  // dump holds. LAMMPS keeps one contact per atom and fix.
  std::vector<std::string> wall_fixes;

  // The dump columns the wall fixes need: ReadOptions::columns, in this order.
  std::vector<std::string> columns() const;

  // The NumericalError of a frame whose `quantity` (the pressure, ‖D‖_∞, ...) is `value`,
  // not finite or above `limit`, under this law. Every force, energy and stiffness scales
  // with k_n, so with `unit_value` (the same quantity under law.unit()) it names the
  // largest k_n that keeps the quantity within the limit.
  [[noreturn]] void refuse_overflow(const Frame& frame, const std::string& quantity, double value, double limit,
                                    double unit_value) const;
};

template <int Dim>
struct ContactNetwork {
  core::ContactGraph<Dim> pairs;  // particle contacts (each from both sides)
  core::ContactGraph<Dim> walls;  // wall contacts: flat planes first, then one per wall fix
  std::vector<int> wall_counts;   // per particle, for the rattler peel
};

// The contacts of the frame within `skin` (flat planes as well; a wall fix's contacts are
// those its flag says). The frame's columns are ContactModel::columns().
template <int Dim>
ContactNetwork<Dim> contact_network(const Frame& frame, const ContactModel& model, double skin);

}  // namespace jamvib
