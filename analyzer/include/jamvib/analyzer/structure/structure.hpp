#pragma once
// [PGS]'s Fig. 1 quantities of one frame, from the same core kernels as the
// plugin's compute contactorder/atom: contacts, rattlers, n_q, ⟨Z_q⟩, Q_L with species
// partials, the isostatic excess, and the pressure tensor and elastic energy of the contact
// law (core/contact_law.hpp, core/stress.hpp; [PGS]'s is the linear f = k_n δ). Walls
// (contact_network.hpp) add their contacts to Z and the rattler peel.

#include <cstddef>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "jamvib/analyzer/structure/contact_network.hpp"
#include "jamvib/analyzer/io/frames.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/io/per_atom_dump.hpp"
#include "jamvib/core/geometry/species.hpp"
#include "jamvib/core/structure/contact_order.hpp"

namespace jamvib {

struct StructureOptions {
  int degree = 6;
  int minimum_contacts = 0;          // rattler threshold; 0: d + 1
  double contact_skin = 0.0;
  ContactModel contacts;             // the law and the walls
  core::SpeciesTypes species;
};

struct StructureResult {
  std::int64_t timestep = 0;
  double time = 0.0;                 // NaN when the dump has no ITEM: TIME
  int dimension = 2;
  std::size_t particles = 0;
  double phi = 0.0;
  core::ContactSummary summary;
  // ⟨Z⟩ of the rigid network + its wall contacts per particle − 2d (frictionless
  // isostaticity: constraints = degrees of freedom, a wall contact one constraint of one
  // particle); the O(1/N) of the free translations is left out, as for a periodic box.
  double isostatic_excess = 0.0;
  double pressure = 0.0;             // tr P / d
  // The contact pressure tensor P = (1/V) Σ_contacts f r n⊗n (core/stress.hpp) in LAMMPS's
  // order xx yy zz xy xz yz (zz, xz, yz are 0 in 2d); particle contacts only, as LAMMPS's.
  std::array<double, 6> pressure_tensor{};
  double energy = 0.0;               // elastic energy per particle (1/N) Σ_contacts U, walls included
  // Kinetic energy per particle (1/N) Σ ½ m v², from the dump's velocities and masses
  // (NaN without them): KE/PE says how far a dynamic frame is from mechanical equilibrium
  // ([PGS] keeps it ~1e-4 near the transitions).
  double kinetic_energy = 0.0;
};

// Per-atom values in frame order, as the plugin compute's per-atom array; `stress` is
// LAMMPS's compute stress/atom (pair part, stress × volume: −W_i of core/stress.hpp) in
// its order xx yy zz xy xz yz.
struct StructurePerAtom {
  std::vector<double> order, contacts, order_same, order_other, rattler;
  std::vector<std::array<double, 6>> stress;
};

// The same per-atom values as dump columns (per_atom_dump.hpp), named for OVITO:
// Coordination (Z, walls included: OVITO's Coordination property; a column "Z" would be
// read as the z coordinate), rattler (1 or 0), Q<L>, Q<L>_same, Q<L>_other (L = degree,
// e.g. Q6), and the stress/atom components as LAMMPS names `compute stress stress/atom`'s
// (OVITO's Stress Tensor): c_stress[1] c_stress[2] c_stress[4] (xx yy xy) in 2d,
// c_stress[1..6] (xx yy zz xy xz yz) in 3d.
std::vector<DumpColumn> structure_dump_columns(const Frame& frame, const StructurePerAtom& per_atom, int degree);
// Their names and units, for a JSON summary.
TableColumns structure_dump_layout(int dimension, int degree);

StructureResult analyse_structure(const Frame& frame, const StructureOptions& options,
                                  StructurePerAtom* per_atom = nullptr);

// The per-frame table: one row per frame with φ̂ and the branch, splitting the sequence at
// its densest frame (compression φ̂ = φ − φ_max ≤ 0 up to it, decompression φ̂ = φ_max − φ
// > 0 after it, as [PGS]'s Fig. 1).
std::string structure_csv(const std::vector<StructureResult>& rows);
// Its columns (names and units; the pressure tensor's components depend on the dimension).
TableColumns structure_columns(int dimension);

}  // namespace jamvib
