// Benchmark (not a test): jamvib's S(q) (per-axis power recurrences) against the direct
// O(N·N_q) sum with cos/sin per particle and wavevector (freud's StaticStructureFactorDirect
// approach), same wavevectors, alternating A B A B; prints medians, their ratio and the
// largest difference between the two S(q).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "jamvib/core/structure/structure_factor.hpp"

using namespace jamvib::core;

static std::vector<double> direct(const std::vector<Eigen::Vector2d>& x, double L, double q_max, double width) {
  const int bins = static_cast<int>(std::ceil(q_max / width)), n_max = static_cast<int>(std::floor(q_max * L / (2 * pi)));
  std::vector<double> s(bins, 0.0), count(bins, 0.0);
  for (int a = -n_max; a <= n_max; ++a)
    for (int b = -n_max; b <= n_max; ++b) {
      const double qx = 2 * pi * a / L, qy = 2 * pi * b / L, q = std::hypot(qx, qy);
      if (q == 0.0 || q >= q_max) continue;
      double c = 0, sn = 0;
      for (const auto& r : x) {
        const double phase = qx * r[0] + qy * r[1];
        c += std::cos(phase);
        sn += std::sin(phase);
      }
      const int bin = std::min(bins - 1, static_cast<int>(q / width));
      s[bin] += (c * c + sn * sn) / x.size();
      count[bin] += 1;
    }
  for (int k = 0; k < bins; ++k) s[k] = count[k] > 0 ? s[k] / count[k] : 0.0;
  return s;
}

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 3000;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 5;
  const double q_max = 20.0, width = 0.05;  // q_max = 20 / r_L
  const double L = std::sqrt(pi * n * (1 + 0.73 * 0.73) / 2 / 0.85);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, L);
  std::vector<Eigen::Vector2d> x(n);
  std::vector<int> species(n, kLarge);
  for (auto& r : x) r = Eigen::Vector2d(u(rng), u(rng));
  std::vector<double> ours_t, direct_t;
  double worst = 0.0;
  for (int k = 0; k < rounds; ++k) {
    auto t0 = std::chrono::steady_clock::now();
    const auto s = structure_factor<2>(x, species, Eigen::Vector2d(L, L), q_max, width);
    auto t1 = std::chrono::steady_clock::now();
    const auto d = direct(x, L, q_max, width);
    auto t2 = std::chrono::steady_clock::now();
    ours_t.push_back(std::chrono::duration<double>(t1 - t0).count());
    direct_t.push_back(std::chrono::duration<double>(t2 - t1).count());
    for (std::size_t b = 0; b < d.size(); ++b) worst = std::max(worst, std::fabs(d[b] - s.s_total[b]));
  }
  std::sort(ours_t.begin(), ours_t.end());
  std::sort(direct_t.begin(), direct_t.end());
  const double a = ours_t[ours_t.size() / 2], b = direct_t[direct_t.size() / 2];
  std::printf("%d %.4g %.4g %.4g %.4g %.4g %.4g %.3f %.2g\n", n, a, ours_t.front(), ours_t.back(), b, direct_t.front(),
              direct_t.back(), a / b, worst);
  return 0;
}
