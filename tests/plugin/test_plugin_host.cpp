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
