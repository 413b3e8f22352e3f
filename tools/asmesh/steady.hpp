// The steady-state test of `asmesh simulate --steady TOL` (docs/cli.md).
//
// A drop is steady when its shape stops changing, not only its D: near the
// turning point of a slowly damped oscillation D is flat while the drop
// still turns and thins (the paper's Fig. 3a case at alpha 0.2 stopped at
// t = 33 with D at its first maximum, 0.834, and went on to settle at 0.66;
// docs/validation.md section 6). So the test watches D and the drop's
// equivalent ellipsoid as a tensor, S = sum_k a_k e_k e_k^T (semi-axes a_k,
// axes e_k), scaled by its mean semi-axis: its six components change when
// the drop lengthens, thins or turns (a turn at rate w moves S by
// w (L - B) / mean), and none of them depends on how the axes are labelled,
// so a near-sphere whose axes are undetermined does not look unsteady.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace asmcli {

/// Least-squares slope of d(t) over the samples [from, to).
inline double ls_slope(const std::vector<double>& t, const std::vector<double>& d, size_t from,
                       size_t to) {
  const double n = static_cast<double>(to - from);
  double st = 0, sd = 0;
  for (size_t i = from; i < to; ++i) {
    st += t[i];
    sd += d[i];
  }
  const double tm = st / n, dm = sd / n;
  double num = 0, den = 0;
  for (size_t i = from; i < to; ++i) {
    num += (t[i] - tm) * (d[i] - dm);
    den += (t[i] - tm) * (t[i] - tm);
  }
  return den > 0 ? num / den : std::numeric_limits<double>::infinity();
}

/// The samples of the trailing window [t - W, t] (at least 6 per half, and
/// the run at least W long) and each half of it: the largest magnitude of
/// the three least-squares slopes of d (infinity while the window is not
/// yet full).
inline double window_rate(const std::vector<double>& t, const std::vector<double>& d,
                          double window) {
  if (t.empty() || t.back() - t.front() < window) return std::numeric_limits<double>::infinity();
  const double t_now = t.back();
  const size_t from = static_cast<size_t>(
      std::lower_bound(t.begin(), t.end(), t_now - window * (1.0 + 1e-12)) - t.begin());
  const size_t mid =
      static_cast<size_t>(std::lower_bound(t.begin(), t.end(), t_now - 0.5 * window) - t.begin());
  const size_t to = t.size();
  if (mid - from < 6 || to - mid < 6) return std::numeric_limits<double>::infinity();
  return std::max({std::fabs(ls_slope(t, d, from, to)), std::fabs(ls_slope(t, d, from, mid)),
                   std::fabs(ls_slope(t, d, mid, to))});
}

/// Components xx, yy, zz, xy, xz, yz of S / mean(a_k) from the semi-axes
/// a[k] and the unit axes e[.][k] (column k).
inline std::array<double, 6> scaled_ellipsoid(const double a[3], const double e[3][3]) {
  const double mean = (a[0] + a[1] + a[2]) / 3.0;
  const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  std::array<double, 6> s{};
  for (int c = 0; c < 6; ++c) {
    double v = 0;
    for (int k = 0; k < 3; ++k) v += a[k] * e[ij[c][0]][k] * e[ij[c][1]][k];
    s[static_cast<size_t>(c)] = mean > 0 ? v / mean : 0.0;
  }
  return s;
}

/// The history of a run and its steady-state rate: the largest window rate
/// (window_rate) of D and of the six components of scaled_ellipsoid().
class SteadyMonitor {
 public:
  explicit SteadyMonitor(double window) : window_(window) {}

  /// Appends a sample; returns the rate over the trailing window.
  double add(double t, double deformation, const std::array<double, 6>& ellipsoid) {
    t_.push_back(t);
    series_[0].push_back(deformation);
    for (size_t c = 0; c < 6; ++c) series_[c + 1].push_back(ellipsoid[c]);
    trim();
    deformation_rate_ = window_rate(t_, series_[0], window_);
    double rate = deformation_rate_;
    for (size_t c = 1; c < series_.size(); ++c)
      rate = std::max(rate, window_rate(t_, series_[c], window_));
    return rate;
  }
  /// The part of the last rate that comes from D alone.
  double deformation_rate() const { return deformation_rate_; }

 private:
  // Drops the samples older than twice the window (keeping one before it,
  // so that the run still counts as at least W long) once they are the
  // larger part: the history stays O(window / dt), not O(steps).
  void trim() {
    const double keep_from = t_.back() - 2.0 * window_;
    const auto old =
        static_cast<size_t>(std::lower_bound(t_.begin(), t_.end(), keep_from) - t_.begin());
    if (old < 2 || 2 * old < t_.size()) return;
    const auto n = static_cast<std::ptrdiff_t>(old - 1);
    t_.erase(t_.begin(), t_.begin() + n);
    for (auto& s : series_) s.erase(s.begin(), s.begin() + n);
  }

  double window_;
  std::vector<double> t_;
  std::array<std::vector<double>, 7> series_;
  double deformation_rate_ = std::numeric_limits<double>::infinity();
};

}  // namespace asmcli
