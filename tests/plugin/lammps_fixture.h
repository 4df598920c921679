#pragma once
// A LAMMPS instance for tests, driven through the C++ API like LAMMPS's own unittest
// fixture: quiet, one per test, with helpers to load the plugin and read atoms by id.

#include <mpi.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace jamvib_test {

class LammpsInstance {
 public:
  // log_file: "none" or a path LAMMPS writes its log to (to check warnings).
  explicit LammpsInstance(const std::string& log_file = "none", MPI_Comm comm = MPI_COMM_WORLD);
  ~LammpsInstance();
  LammpsInstance(const LammpsInstance&) = delete;
  LammpsInstance& operator=(const LammpsInstance&) = delete;

  void command(const std::string& line);
  void commands(const std::vector<std::string>& lines);
  void load_plugin();

  LAMMPS_NS::LAMMPS* lmp() const { return lmp_; }
  // Per-atom double property gathered over all ranks, ordered by atom id (1..N).
  std::vector<double> gather(const std::string& name, int components) const;
  // Per-atom array of a compute or fix ("c_ID", "f_ID") with `columns` columns, by atom id.
  std::vector<double> per_atom(const std::string& name, int columns) const;
  // Entry of a compute's global vector (NaN when the compute has none).
  double compute_vector(const std::string& compute_id, int entry) const;
  double box_length(int dim) const;
  // Columns of a fix's per-atom array (stock styles grow columns between releases).
  int fix_per_atom_columns(const std::string& fix_id) const;
  // Whether this LAMMPS has the style ("fix", "compute", ...): stock peers are missing in
  // older releases, and the comparison with them is then skipped.
  bool has_style(const std::string& category, const std::string& name) const;
  double fix_scalar(const std::string& fix_id) const;
  double fix_vector(const std::string& fix_id, int index) const;

 private:
  LAMMPS_NS::LAMMPS* lmp_;
};

// Message of the LAMMPS error raised by the command, "" when none was raised.
std::string error_of(LammpsInstance& lammps, const std::string& line);

int mpi_rank();
int mpi_size();
std::string scratch_file(const std::string& stem);  // same path on every rank
// Rank 0 writes LAMMPS's files; the other ranks may read them only after this barrier.
void barrier();
// Removes a scratch file once every rank is done with it.
void remove_scratch(const std::string& path);

}  // namespace jamvib_test
