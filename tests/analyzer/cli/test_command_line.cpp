// Splitting jamvib's own arguments from PETSc/SLEPc options.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "jamvib/analyzer/parallel/petsc_session.hpp"

TEST(CommandLine, SplitsPetscOptionsWithValues) {
  const char* argv[] = {"jamvib", "modes", "--nev", "10", "-eps_tol", "1e-9", "-st_type", "sinvert",
                        "frame.dump", "-eps_target", "-0.5", "-log_view", "--quiet"};
  const auto split = jamvib::split_petsc_options(13, argv);
  const std::vector<std::string> own = {"jamvib", "modes", "--nev", "10", "frame.dump", "--quiet"};
  const std::vector<std::string> petsc = {"jamvib", "-eps_tol", "1e-9", "-st_type", "sinvert",
                                          "-eps_target", "-0.5", "-log_view"};
  EXPECT_EQ(split.own, own);
  EXPECT_EQ(split.petsc, petsc);
}

TEST(CommandLine, ShortFlagsStayOwn) {
  const char* argv[] = {"jamvib", "-h", "-q"};
  const auto split = jamvib::split_petsc_options(3, argv);
  EXPECT_EQ(split.own.size(), 3u);
  EXPECT_EQ(split.petsc.size(), 1u);
}
