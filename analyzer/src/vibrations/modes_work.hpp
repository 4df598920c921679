#pragma once
// The working state of one frame's spectral analysis, shared by the per-method functions
// behind analyse_modes (modes_methods.cpp): the matrix and its scales, the alpha grid, the
// mode counts N(omega) gathered so far, and the steps several methods share. Private to
// the analyzer library.

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "jamvib/analyzer/vibrations/alpha_estimator.hpp"
#include "jamvib/analyzer/vibrations/dynamical_matrix.hpp"
#include "jamvib/analyzer/vibrations/eigensolver.hpp"
#include "jamvib/analyzer/parallel/petsc_handles.hpp"
#include "jamvib/analyzer/vibrations/vibrations.hpp"

namespace jamvib::modes {

// Nonzero frequencies (ascending) of a list of eigenvalues, with the zero and negative counts.
struct Classified {
  std::vector<double> omega;
  std::int64_t zero = 0, negative = 0;
};
Classified classify(const std::vector<double>& eigenvalues, double threshold);

// Edges of `bins` bins over [lower, upper], logarithmic or linear.
std::vector<double> bin_edges(int bins, bool logarithmic, double lower, double upper);
// Histogram of a sorted frequency list; bins outside [covered_lower, covered_upper] are incomplete.
void histogram_of_modes(const std::vector<double>& omega, double covered_lower, double covered_upper, DosHistogram& dos);

// N(ω), the number of nonzero modes below ω, from whichever source a method has: the
// computed modes where they are complete (all of them below ω_K for `lowest`, every mode
// in [a, b] for `window`, the whole spectrum for `dense`), an inertia count elsewhere.
// Counts are remembered, so an α edge that is also a DOS edge costs nothing twice.
class ModeCounts {
 public:
  explicit ModeCounts(double threshold) : threshold_(threshold) {}
  // Nonzero frequencies (ascending) complete over [lower, upper], with `base` below lower.
  void set_modes(const std::vector<double>* omega, double lower, double upper, std::int64_t base) {
    modes_ = omega;
    lower_ = lower;
    upper_ = upper;
    base_ = base;
  }
  // The caller's factorisation, with the eigenvalue count at or below the zero threshold.
  void set_counter(InertiaCounter* counter, std::int64_t nonpositive) {
    counter_ = counter;
    nonpositive_ = nonpositive;
  }

  std::int64_t below(double omega) {
    if (omega * omega <= threshold_) return 0;
    if (modes_ && omega >= lower_ && omega <= upper_) {
      from_modes_ = true;
      return base_ + (std::lower_bound(modes_->begin(), modes_->end(), omega) - modes_->begin());
    }
    const auto found = known_.find(omega);
    if (found != known_.end()) return found->second;
    // Every method that leaves ω uncovered by its modes has a factorisation to count with.
    if (!counter_) throw std::logic_error("ModeCounts: no modes cover omega and no factorisation counts it");
    from_inertia_ = true;
    return known_[omega] = counter_->below(omega * omega) - nonpositive_;
  }
  // Whether every point in [lower, upper] is covered by the modes.
  bool modes_cover(double lower, double upper) const { return modes_ && lower >= lower_ && upper <= upper_; }
  const std::vector<double>* modes() const { return modes_; }
  std::int64_t base() const { return base_; }
  std::string source() const {
    return from_modes_ && from_inertia_ ? "modes+inertia" : from_inertia_ ? "inertia" : "modes";
  }
  void reset_sources() { from_modes_ = from_inertia_ = false; }

 private:
  double threshold_;
  const std::vector<double>* modes_ = nullptr;
  double lower_ = 0.0, upper_ = -1.0;
  std::int64_t base_ = 0;
  InertiaCounter* counter_ = nullptr;
  std::int64_t nonpositive_ = 0;
  std::map<double, std::int64_t> known_;
  bool from_modes_ = false, from_inertia_ = false;
};

// α over the grid window [k_lower, k_upper] by the chosen estimator.
AlphaFit estimate_alpha(ModeCounts& counts, const AlphaGrid& grid, AlphaWindow window, AlphaEstimator estimator,
                        int bootstrap);

// The K eigenpairs nearest σ, checked by inertia: every eigenvalue between the smallest
// and the largest returned must be among them. Krylov–Schur can return only part of a
// degenerate level (a perfect crystal's 6- and 12-fold shells); then the interval is
// solved again by spectrum slicing, which counts by inertia and so returns every member.
struct CheckedNear {
  EigenSolution solution;
  std::int64_t counted = -1;  // eigenvalues in the returned range, by inertia
  bool complete = true;
  std::string note;
  double seconds_counts = 0.0;
};
// `counter` holds the factorisation the caller counted `negative` and `zero` with; the
// range check reuses it. from_bottom (the lowest modes of a rigid network: every zero
// mode deflated, none negative returned): the range is taken from −τ‖D‖, below which
// `negative` is already counted, so the check costs one factorisation, not two, and also
// proves that no mode below the returned ones is missing.
CheckedNear solve_near_checked(Mat matrix, NearRequest request, double threshold, double norm, InertiaCounter& counter,
                               std::int64_t negative, std::int64_t zero, bool from_bottom = false);

// One frame's analysis in progress: what every method reads, and the result it fills.
struct ModesWork {
  const Frame& frame;
  const ModesOptions& options;
  const DynamicalMatrix& dynamical;
  ModesResult& result;
  Mat matrix;
  double norm;       // ‖D‖_∞
  double threshold;  // |λ| at or below this is a zero mode
  AlphaGrid grid;
  AlphaWindow window;
  int octave;        // grid bins per factor 2 in ω: the shift of α's two neighbour windows
  bool add_lowest;   // auto beyond the dense limit: also the K lowest modes
  ModeCounts mode_counts;
  Classified modes;  // the computed nonzero frequencies, for the counts
  Stopwatch solve_clock;

  // The modes a K-pair solve may return: all but the deflated rigid translations.
  std::int64_t deflatable() const;
  // The K modes nearest σ (translations deflated, never the modes asked for), checked,
  // into the result.
  void near_modes(InertiaCounter& counter, int count, double target, const char* name, bool from_bottom = false);
  // The K lowest modes, and the counts they make complete.
  void lowest_modes(InertiaCounter& counter, int count);
  // α over the window and the two windows an octave below and above, from the counts the
  // method has.
  void fit_alphas();
};

// One function per method (ModesMethod); `auto` is resolved before.
void by_dense(ModesWork& work);
void by_lowest(ModesWork& work);
void by_target(ModesWork& work);
void by_window(ModesWork& work);
void by_inertia(ModesWork& work);
void by_kpm(ModesWork& work);

}  // namespace jamvib::modes
