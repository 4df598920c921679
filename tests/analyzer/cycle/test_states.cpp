// The three states of [PGS] Figs. 3 and 5 (`jamvib states`) and the main job's summary over
// realisations (`jamvib summary`), on small hand-made tables: which frame is picked, which
// are skipped and why, the errors when none qualifies, frames in 3d, and the mean and
// spread of values with one missing.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "jamvib/analyzer/errors.hpp"
#include "jamvib/analyzer/io/tables.hpp"
#include "jamvib/analyzer/cycle/states.hpp"
#include "jamvib/analyzer/cycle/summary.hpp"

namespace {

// A fresh folder for one test's files, removed with it.
class Folder {
 public:
  Folder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "jamvib_states_XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~Folder() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name, const std::string& text) const {
    const std::filesystem::path full = path_ / name;
    std::filesystem::create_directories(full.parent_path());
    std::ofstream(full) << text;
    return full.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Columns in another order than the writers use, and columns the rule does not read: the
// tables are read by name.
const char* kStructure =
    "branch,time,step,phi,ke_pe\n"
    "compression,0,100,0.8000,1e-4\n"
    "compression,1,200,0.8300,2e-4\n"
    "compression,2,300,0.8350,nan\n"
    "compression,3,400,0.8400,4e-4\n"
    "compression,4,450,0.8420,\n"
    "compression,5,500,0.8450,5e-4\n"
    "compression,6,600,0.9000,6e-4\n"
    "decompression,7,700,0.8700,6e-4\n"
    "decompression,8,800,0.8480,7e-4\n"
    "decompression,9,900,0.8420,8e-4\n"
    "decompression,10,1000,0.8410,9e-4\n"
    "decompression,11,1100,0.8000,1e-3\n";

// Step 200 (phi 0.83) is floppy (two extra zero modes), 300 has no dofs (all rattlers), 400
// no alpha ("" as older tables wrote it), 450 is missing from the table, 500 is rigid; on
// decompression 1000 has "nan" for alpha, 900 is missing, 800 is rigid.
const char* kModes2d =
    "step,phi,dofs,zero_modes,negative_modes,alpha\n"
    "100,0.80,400,9,0,\n"
    "200,0.83,400,4,0,1.2\n"
    "300,0.835,0,0,0,nan\n"
    "400,0.84,400,2,0,\n"
    "500,0.845,400,2,0,0.8\n"
    "600,0.90,400,2,1,1.5\n"
    "700,0.87,400,2,0,1.4\n"
    "800,0.848,400,2,0,1.1\n"
    "1000,0.841,400,2,0,nan\n"
    "1100,0.80,400,7,0,\n";

jamvib::CsvTable structure_table(const Folder& folder, const std::string& name, const std::string& text) {
  return jamvib::read_states_structure(folder.file(name, text));
}

jamvib::CsvTable modes_table(const Folder& folder, const std::string& name, const std::string& text) {
  return jamvib::read_states_modes(folder.file(name, text));
}

std::string modes_json(int dimension) {
  const std::string frame = "{\"timestep\": 100, \"dimension\": " + std::to_string(dimension) + "}";
  return "{\"command\": \"modes\", \"frames\": [" + frame + ", " + frame + "]}\n";
}

std::string error_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "(no error)";
}

}  // namespace

// On each branch the least dense frame at or above the density that is rigid and has an
// alpha; phi_max the densest frame.
TEST(States, PicksTheLeastDenseRigidFrameAboveEachDensity) {
  Folder folder;
  const auto structure = structure_table(folder, "structure.csv", kStructure);
  const auto modes = modes_table(folder, "modes.csv", kModes2d);
  const jamvib::ThreeStates states = jamvib::choose_states(structure, modes, 0.83, 0.841, 2);
  EXPECT_EQ(states.phi_max.step, 600);
  EXPECT_DOUBLE_EQ(states.phi_max.phi, 0.90);
  EXPECT_EQ(states.phi_max.reason, "the densest frame (phi 0.9000)");
  EXPECT_EQ(states.phi_J.step, 500);
  EXPECT_EQ(states.phi_J.branch, "compression");
  EXPECT_EQ(states.phi_uJ.step, 800);
  EXPECT_EQ(states.phi_uJ.branch, "decompression");
  EXPECT_EQ(states.dimension, 2);
  EXPECT_EQ(states.phi_J.reason,
            "the least dense compression frame with phi >= phi_J = 0.8300 whose network is rigid (2 zero modes after "
            "rattler removal, alpha fitted): phi 0.8450, 4 denser-side frame(s) before it skipped as floppy or "
            "without modes");
}

// Floppy frames (more zero modes than d), frames without dofs, without an alpha ("" or
// "nan") and frames missing from the modes table are skipped and counted.
TEST(States, SkipsFloppyFramesAndFramesWithoutModes) {
  Folder folder;
  const auto structure = structure_table(folder, "structure.csv", kStructure);
  const auto modes = modes_table(folder, "modes.csv", kModes2d);
  const jamvib::ThreeStates states = jamvib::choose_states(structure, modes, 0.83, 0.841, 2);
  EXPECT_EQ(states.phi_J.skipped, 4u);   // 200 floppy, 300 no dofs, 400 no alpha, 450 not in modes.csv
  EXPECT_EQ(states.phi_uJ.skipped, 2u);  // 1000 alpha nan, 900 not in modes.csv
  // The density itself is in the pool ("at or above"): at phi_J = 0.845 the pick is 500.
  EXPECT_EQ(jamvib::choose_states(structure, modes, 0.845, 0.841, 2).phi_J.skipped, 0u);
  EXPECT_EQ(jamvib::choose_states(structure, modes, 0.845, 0.841, 2).phi_J.step, 500);
}

TEST(States, NoQualifyingFrameIsAClearError) {
  Folder folder;
  const auto structure = structure_table(folder, "structure.csv", kStructure);
  const auto modes = modes_table(folder, "modes.csv", kModes2d);
  EXPECT_EQ(error_of([&] { jamvib::choose_states(structure, modes, 0.91, 0.841, 2); }),
            "no compression frame at or above phi_J = 0.9100 has a rigid network with modes");
  EXPECT_EQ(error_of([&] { jamvib::choose_states(structure, modes, 0.83, 0.88, 2); }),
            "no decompression frame at or above phi_uJ = 0.8800 has a rigid network with modes");
  EXPECT_EQ(error_of([&] { jamvib::choose_states(structure, modes, std::nan(""), 0.841, 2); }),
            "no phi_J was found on the compression branch");
  EXPECT_EQ(error_of([&] { jamvib::choose_states(structure, modes, 0.83, std::nan(""), 2); }),
            "no phi_uJ was found on the decompression branch");
  EXPECT_THROW(jamvib::choose_states(structure, modes, std::nan(""), 0.841, 2), jamvib::UsageError);
  // From the files: a phi_J of null in the jamming summary is the same error.
  const std::string jamming = folder.file("jamming.json", R"({"phi_J": {"phi": null}, "phi_uJ": {"phi": 0.841}})");
  folder.file("modes.json", modes_json(2));
  EXPECT_EQ(error_of([&] { jamvib::choose_states(structure.path, modes.path, jamming); }),
            "no phi_J was found on the compression branch");
  // A structure row without a phi names the file and line.
  const std::string holed = folder.file("holed.csv", "step,phi,branch\n100,0.80,compression\n200,nan,compression\n");
  const std::string message = error_of([&] {
    jamvib::choose_states(jamvib::read_states_structure(holed), modes, 0.8, 0.8, 2);
  });
  EXPECT_NE(message.find(holed + ":3"), std::string::npos) << message;
}

// In 3d the rigid translations are 3 zero modes: the dimension comes from the modes JSON
// beside the table, and a frame with 2 zero modes is not a rigid 3d network.
TEST(States, ThreeDimensionsWantThreeZeroModes) {
  Folder folder;
  const std::string structure = folder.file("structure.csv", kStructure);
  std::string modes_text = kModes2d;
  // 500 and 800 as rigid 3d frames (3 zero modes); the rest keeps its 2d counts.
  for (const std::string step : {"500,0.845,400,", "800,0.848,400,"}) {
    const auto at = modes_text.find(step);
    modes_text.replace(at + step.size(), 1, "3");
  }
  const std::string modes = folder.file("modes3d.csv", modes_text);
  folder.file("modes3d.json", modes_json(3));
  const std::string jamming =
      folder.file("jamming.json", R"({"phi_J": {"phi": 0.83}, "phi_uJ": {"phi": 0.841}, "on": "rigid"})");
  EXPECT_EQ(jamvib::modes_dimension(modes), 3);
  const jamvib::ThreeStates states = jamvib::choose_states(structure, modes, jamming);
  EXPECT_EQ(states.dimension, 3);
  EXPECT_EQ(states.phi_J.step, 500);
  EXPECT_EQ(states.phi_uJ.step, 800);
  EXPECT_NE(states.phi_J.reason.find("(3 zero modes after rattler removal"), std::string::npos);
  // Given d = 2 instead (--dim 2), 500 and 800 with their 3 zero modes are floppy, and the
  // next frames with 2 zero modes and an alpha win.
  const jamvib::ThreeStates as_2d = jamvib::choose_states(structure, modes, jamming, 2);
  EXPECT_EQ(as_2d.phi_J.step, 600);
  EXPECT_EQ(as_2d.phi_uJ.step, 700);
  // Without the JSON beside the table the dimension is unknown: an error naming it.
  std::filesystem::remove(folder.path() + "/modes3d.json");
  const std::string message = error_of([&] { jamvib::choose_states(structure, modes, jamming); });
  EXPECT_NE(message.find("modes3d.json"), std::string::npos) << message;
  EXPECT_NE(message.find("--dim"), std::string::npos) << message;
}

TEST(Summary, MeanAndSampleSpreadLeaveMissingValuesOut) {
  const double nan = std::nan("");
  const jamvib::Estimate three = jamvib::mean_and_spread({0.82, nan, 0.84, 0.86});
  EXPECT_EQ(three.count, 3u);
  EXPECT_NEAR(three.mean, 0.84, 1e-15);
  EXPECT_NEAR(three.spread, 0.02, 1e-15);  // sample standard deviation: sqrt((4 + 0 + 4) e-4 / 2)
  // One value: its own uncertainty (that realisation's, not the first's), or unknown (NaN)
  // without one: a single realisation has no spread to show.
  const jamvib::Estimate one = jamvib::mean_and_spread({nan, 0.83}, {0.5, 0.004});
  EXPECT_EQ(one.count, 1u);
  EXPECT_DOUBLE_EQ(one.mean, 0.83);
  EXPECT_DOUBLE_EQ(one.spread, 0.004);
  EXPECT_TRUE(std::isnan(jamvib::mean_and_spread({0.83}).spread));
  EXPECT_TRUE(std::isnan(jamvib::mean_and_spread({0.83}, {nan}).spread));
  EXPECT_EQ(jamvib::mean_and_spread({nan, nan}).count, 0u);
  EXPECT_DOUBLE_EQ(jamvib::median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(jamvib::median({4.0, 1.0, 2.0, 3.0}), 2.5);
  EXPECT_TRUE(std::isnan(jamvib::median({})));
}

// A realisation folder by hand: medians near the transitions skip missing KE/PE and alpha
// ("" and "nan"), alpha at the densest frame, the quenched count of rigid frames with
// negative modes (d zero modes from the quenched modes JSON); then the system's mean and
// spread over two realisations, one of them without a phi_uJ.
TEST(Summary, RealisationsAndTheirMeanAndSpread) {
  Folder folder;
  const std::string system = folder.path() + "/bidisperse";
  const auto realisation = [&](const std::string& sub, const std::string& phi_uj) {
    const std::string dir = "bidisperse" + sub + "/";
    folder.file(dir + "structure.csv", kStructure);
    folder.file(dir + "modes.csv", kModes2d);
    folder.file(dir + "jamming.json", R"({"phi_J": {"phi": 0.8325, "uncertainty": 0.001, "half_rise_phi": 0.832},
                                          "phi_uJ": {"phi": )" + phi_uj + R"(, "uncertainty": 0.002, "half_rise_phi": null}})");
    folder.file(dir + "alpha.json", R"({"compression": {"valid": true, "nu": 0.6, "nu_error": 0.05},
                                        "decompression": {"valid": false}, "nu_range": {"compression": [0.5, 0.7]}})");
  };
  realisation("", "0.8395");
  realisation("/realisation1", "null");
  folder.file("bidisperse/quenched/alpha.json", R"({"compression": {"nu": 0.61}, "decompression": {"nu": 0.66}})");
  folder.file("bidisperse/quenched/jamming.json", R"({"phi_J": {"phi": 0.831}, "phi_uJ": {"phi": 0.842}})");
  folder.file("bidisperse/quenched/modes.csv", kModes2d);
  folder.file("bidisperse/quenched/modes.json", modes_json(2));
  // Quenched phi_J 0.831: compression frames 0.833 <= phi <= 0.841 are 300 and 400.
  folder.file("bidisperse/quenched/structure.csv",
              "branch,time,step,phi,ke_pe,Z_rigid\n"
              "compression,0,200,0.8300,0,3.5\n"
              "compression,1,300,0.8350,0,4.1\n"
              "compression,2,400,0.8400,0,4.3\n"
              "compression,3,500,0.8450,0,4.6\n"
              "decompression,4,800,0.8480,0,4.7\n");
  folder.file("bidisperse/realisation10/ignored-without-count", "");

  const nlohmann::json run = jamvib::summarise_realisation(system, "bidisperse");
  EXPECT_EQ(run["folder"], "bidisperse");
  EXPECT_DOUBLE_EQ(run["phi_J"].get<double>(), 0.8325);
  EXPECT_DOUBLE_EQ(run["phi_J_error"].get<double>(), 0.001);
  EXPECT_DOUBLE_EQ(run["phi_max_frame"].get<double>(), 0.90);
  EXPECT_TRUE(run["phi_uJ_half_rise"].is_null());
  EXPECT_TRUE(run["nu_decompression"].is_null());
  EXPECT_EQ(run["nu_range"]["compression"][1], 0.7);
  // Compression frames 0.8345 <= phi <= 0.8425: 300 (ke_pe nan), 400 (4e-4), 450 ("").
  EXPECT_DOUBLE_EQ(run["ke_pe_near_phi_J"].get<double>(), 4e-4);
  // Their alpha: 300 nan, 400 "", 450 not in modes.csv: none.
  EXPECT_TRUE(run["alpha_near_phi_J"].is_null());
  // Decompression 0.8415 <= phi <= 0.8495: 900 (ke_pe 8e-4, not in modes.csv), 800 (7e-4,
  // alpha 1.1); 1000 at phi - phi_uJ = 0.0015 is too close.
  EXPECT_DOUBLE_EQ(run["ke_pe_near_phi_uJ"].get<double>(), 7.5e-4);
  EXPECT_DOUBLE_EQ(run["alpha_near_phi_uJ"].get<double>(), 1.1);
  EXPECT_DOUBLE_EQ(run["alpha_at_phi_max"].get<double>(), 1.5);
  ASSERT_TRUE(run.contains("quenched"));
  EXPECT_EQ(run["quenched"]["rigid_frames_with_negative_modes"], 1);  // step 600
  EXPECT_DOUBLE_EQ(run["quenched"]["nu_decompression"].get<double>(), 0.66);
  EXPECT_DOUBLE_EQ(run["quenched"]["z_rigid_near_phi_J"].get<double>(), 4.2);
  EXPECT_TRUE(run["quenched"]["alpha_near_phi_J"].is_null());  // 300: nan, 400: ""
  EXPECT_TRUE(run["z_rigid_near_phi_J"].is_null());             // the dynamic table has no Z_rigid

  const std::vector<std::string> folders = jamvib::realisation_folders(system);
  ASSERT_EQ(folders.size(), 3u);  // the folder, realisation1, realisation10 (in order of K)
  EXPECT_EQ(folders[2], system + "/realisation10");
  EXPECT_EQ(jamvib::realisation_folders(system, 2).size(), 2u);

  nlohmann::json runs = nlohmann::json::array({run, jamvib::summarise_realisation(system + "/realisation1", "b/r1")});
  runs[1]["phi_J"] = 0.8525;
  EXPECT_FALSE(runs[1].contains("quenched"));
  const nlohmann::json entry = jamvib::summarise_system(runs);
  EXPECT_EQ(entry["realisations"].size(), 2u);
  EXPECT_NEAR(entry["phi_J"]["mean"].get<double>(), 0.8425, 1e-15);
  EXPECT_NEAR(entry["phi_J"]["spread"].get<double>(), std::sqrt(2.0) * 0.01, 1e-15);
  // phi_uJ only in the first: its own uncertainty.
  EXPECT_EQ(entry["phi_uJ"]["n"], 1);
  EXPECT_DOUBLE_EQ(entry["phi_uJ"]["spread"].get<double>(), 0.002);
  EXPECT_FALSE(entry.contains("nu_decompression"));
  EXPECT_FALSE(entry.contains("alpha_near_phi_J"));
  EXPECT_DOUBLE_EQ(entry["alpha_at_phi_max"]["spread"].get<double>(), 0.0);  // two equal values
  // One value without an own error: no spread (null), and the line shows none.
  EXPECT_EQ(entry["ke_pe_near_phi_uJ"]["n"], 1);
  EXPECT_TRUE(entry["ke_pe_near_phi_uJ"]["spread"].is_null());
  // Nested quantities average as the top-level ones: one realisation has them.
  EXPECT_DOUBLE_EQ(entry["quenched"]["phi_J"]["mean"].get<double>(), 0.831);
  EXPECT_EQ(entry["quenched"]["z_rigid_near_phi_J"]["n"], 1);
  EXPECT_FALSE(entry.contains("z_rigid_near_phi_J"));
  EXPECT_EQ(jamvib::summary_line("bidisperse", entry),
            "bidisperse: phi_J 0.8425 +- 0.014, phi_uJ 0.8395 +- 0.002, nu 0.6 +- 0 / n/a; alpha near phi_J n/a, "
            "at phi_max 1.5 +- 0; KE/PE near phi_J 0.0004 +- 0, near phi_uJ 0.00075");
  // A system none of whose realisations has phi_uJ (a header-only or one-branch table) has
  // no headline density: refused, naming the system and the branch.
  const nlohmann::json without = nlohmann::json::array({runs[1]});
  try {
    jamvib::summarise_system(without, "bidisperse");
    ADD_FAILURE() << "a system without phi_uJ was summarised";
  } catch (const jamvib::UsageError& error) {
    EXPECT_NE(std::string(error.what()).find("no realisation of bidisperse has phi_uJ"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("decompression branch"), std::string::npos) << error.what();
  }
}

// The frames Fig. 3 draws beside the states: among the modes rows with dofs (300 has
// none), split at the densest (600): compression 100 200 400 500, decompression 700 800
// 1000 1100; each has 4 frames, so a stride of 1 takes all of them but the states (500,
// 800).
TEST(States, DrawsUpToFourFramesOfEachBranchBesideTheStates) {
  Folder folder;
  const auto states = jamvib::choose_states(structure_table(folder, "structure.csv", kStructure),
                                            modes_table(folder, "modes.csv", kModes2d), 0.83, 0.841, 2);
  EXPECT_EQ(states.drawn_compression, (std::vector<long long>{100, 200, 400}));
  EXPECT_EQ(states.drawn_decompression, (std::vector<long long>{700, 1000, 1100}));
  EXPECT_EQ(states.dos_steps(), (std::vector<long long>{500, 600, 800, 100, 200, 400, 700, 1000, 1100}));
}
