// The installed host lmp executable (a separate process, not under mpiexec) loads the
// plugin and `plugin list` names every style.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "plugin_styles.h"

// The installed lmp executable (not only the library) loads it, and `plugin list` names
// every style; the plugin was compiled for this very LAMMPS version (no mismatch note).
TEST(PluginLoad, PluginListInHostExecutable) {
  const std::string input = "/tmp/jamvib-test-" + std::to_string(getpid()) + "-plugin-list.in";
  {
    std::ofstream out(input);
    out << "plugin load " << JAMVIB_PLUGIN_FILE << "\nplugin list\n";
  }
  const std::string command = std::string(JAMVIB_LAMMPS_BINARY) + " -nocite -log none -in " + input + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  std::remove(input.c_str());
  EXPECT_EQ(status, 0) << output;
  for (const auto& [category, name] : kStyles)
    EXPECT_NE(output.find(std::string(category) + " style plugin " + name), std::string::npos) << output;
  EXPECT_EQ(output.find("compiled for LAMMPS version"), std::string::npos) << output;
}

namespace {
std::string run_command(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  if (!pipe) return output;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  pclose(pipe);
  return output;
}

// The file the dynamic loader picks for `library` in `ldd binary`, with symlinks resolved.
std::string resolved_dependency(const std::string& binary, const std::string& library) {
  return run_command("ldd " + binary + " | awk '/" + library + "/ {print $3}' | xargs -r readlink -f | tr -d '\\n'");
}
}  // namespace

// The host lmp and the plugin both resolve liblammps to the host build (not a system
// liblammps0 from Debian's 2021 package) and link Open MPI.
TEST(PluginHost, LinksTheHostLammpsAndOpenMpi) {
  const std::string host_library = run_command(std::string("readlink -f ") + JAMVIB_LAMMPS_LIBRARY + " | tr -d '\\n'");
  ASSERT_FALSE(host_library.empty());
  EXPECT_EQ(resolved_dependency(JAMVIB_LAMMPS_BINARY, "liblammps"), host_library);
  EXPECT_EQ(resolved_dependency(JAMVIB_PLUGIN_FILE, "liblammps"), host_library);
  // The same MPI library as the host (Open MPI's libmpi.so.40; MPICH's is libmpi.so.12).
  const std::string mpi = resolved_dependency(JAMVIB_PLUGIN_FILE, "libmpi.so.40");
  EXPECT_NE(mpi, "");
  EXPECT_EQ(mpi, resolved_dependency(JAMVIB_LAMMPS_BINARY, "libmpi.so.40"));
}
