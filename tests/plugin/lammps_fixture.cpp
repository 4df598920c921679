#include "lammps_fixture.h"

#include "domain.h"
#include "exceptions.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "lammps_compat.h"
#include "library.h"
#include "modify.h"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace jamvib_test {

LammpsInstance::LammpsInstance(const std::string& log_file, MPI_Comm comm) {
  std::vector<std::string> words = {"jamvib-test", "-log", log_file, "-screen", "none", "-nocite"};
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  lmp_ = new LAMMPS_NS::LAMMPS(static_cast<int>(argv.size()), argv.data(), comm);
}

LammpsInstance::~LammpsInstance() { delete lmp_; }

void LammpsInstance::command(const std::string& line) { lmp_->input->one(line); }

void LammpsInstance::commands(const std::vector<std::string>& lines) {
  for (const auto& line : lines) command(line);
}

void LammpsInstance::load_plugin() { command(std::string("plugin load ") + JAMVIB_PLUGIN_FILE); }

std::vector<double> LammpsInstance::gather(const std::string& name, int components) const {
  const auto natoms = static_cast<size_t>(lammps_get_natoms(lmp_));
  std::vector<double> values(natoms * static_cast<size_t>(components));
  lammps_gather_atoms(lmp_, const_cast<char*>(name.c_str()), 1, components, values.data());
  return values;
}

std::vector<double> LammpsInstance::per_atom(const std::string& name, int columns) const {
  const auto natoms = static_cast<size_t>(lammps_get_natoms(lmp_));
  std::vector<double> values(natoms * static_cast<size_t>(columns));
  lammps_gather(lmp_, const_cast<char*>(name.c_str()), 1, columns, values.data());
  return values;
}

double LammpsInstance::compute_vector(const std::string& compute_id, int entry) const {
  auto* values =
      static_cast<double*>(lammps_extract_compute(lmp_, compute_id.c_str(), LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR));
  return values ? values[entry] : NAN;
}

int LammpsInstance::fix_per_atom_columns(const std::string& fix_id) const {
  return LAMMPS_NS::jamvib_compat::fix_by_id(lmp_->modify, fix_id)->size_peratom_cols;
}

bool LammpsInstance::has_style(const std::string& category, const std::string& name) const {
  return lammps_has_style(lmp_, category.c_str(), name.c_str()) != 0;
}

double LammpsInstance::box_length(int dim) const { return lmp_->domain->prd[dim]; }

double LammpsInstance::fix_scalar(const std::string& fix_id) const {
  return LAMMPS_NS::jamvib_compat::fix_by_id(lmp_->modify, fix_id)->compute_scalar();
}

double LammpsInstance::fix_vector(const std::string& fix_id, int index) const {
  return LAMMPS_NS::jamvib_compat::fix_by_id(lmp_->modify, fix_id)->compute_vector(index);
}

std::string error_of(LammpsInstance& lammps, const std::string& line) {
  try {
    lammps.command(line);
  } catch (LAMMPS_NS::LAMMPSException& error) {
    return error.what();
  }
  return "";
}

int mpi_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int mpi_size() {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

std::string scratch_file(const std::string& stem) {
  int pid = static_cast<int>(getpid());
  MPI_Bcast(&pid, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return "/tmp/jamvib-test-" + std::to_string(pid) + "-" + stem;
}

void barrier() { MPI_Barrier(MPI_COMM_WORLD); }

void remove_scratch(const std::string& path) {
  barrier();
  if (mpi_rank() == 0) std::remove(path.c_str());
}

}  // namespace jamvib_test
