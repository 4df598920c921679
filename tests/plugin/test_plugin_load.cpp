// The plugin loads into the host LAMMPS and registers every jamvib style. A failed
// `plugin load` only warns in LAMMPS, so the styles themselves are asserted.
#include <gtest/gtest.h>

#include "library.h"

#include <array>
#include <string>

#include "lammps_fixture.h"

#include "plugin_styles.h"

TEST(PluginLoad, RegistersEveryStyleThroughTheLibrary) {
  jamvib_test::LammpsInstance lammps;
  // In newer releases (4Jul2026, not 4Feb2025) a new instance restores the plugins an
  // earlier instance of the process loaded: the styles are then there before this load.
  if (lammps_plugin_count() == 0) {
    for (const auto& [category, name] : kStyles)
      EXPECT_FALSE(lammps_has_style(lammps.lmp(), category, name)) << category << " " << name << " before load";
  }
  lammps.load_plugin();
  for (const auto& [category, name] : kStyles)
    EXPECT_TRUE(lammps_has_style(lammps.lmp(), category, name)) << category << " " << name << " after load";
}
