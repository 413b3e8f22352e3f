// `asmesh simulate`: drops in a linear Stokes flow (shear, axisymmetric
// strain, planar extension or none) by boundary integrals, eq. (17)-(18) of
// the paper, time-stepped with asm_step and restructured after every step
// (Sec. 4). Writes a .pvd/.vtp series, Draco frames, timeseries.csv with the
// deformation of the first drop, summary.json and pictures. docs/cli.md.
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.hpp"
#include "steady.hpp"

#ifndef ASMESH_CLI_TOOLS_DIR
#define ASMESH_CLI_TOOLS_DIR ""
#endif

namespace asmcli {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kPi = 3.14159265358979323846;

/// Exit status of a run that stopped at --max-steps or --t-max before its
/// goal (--t-end or --steady); everything is written all the same.
constexpr int kExitNotReached = 3;
/// Exit status after SIGINT/SIGTERM: outputs written up to the last step.
constexpr int kExitInterrupted = 130;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

enum class Flow { kNone, kShear, kStrain, kPlanar };

struct SimulateOptions {
  std::string input;
  std::string flow = "shear";
  double ca = 0.3;
  double lambda = 1.0;
  double alpha = 0.2;
  double t_end = 0.0;
  double steady = 0.0;
  double steady_window = 2.0;
  double t_max = 1000.0;
  std::string output = "out/simulate";
  int every = 10;
  bool json = false;
  int level = 3;
  int64_t max_steps = 1000000;
  double dt_factor = 0.1;
  double dt = 0.0;
  int draco_bits = 0;
  double bem_tolerance = 1e-8;
  int threads = 0;
  bool full_velocity = false;
  bool no_plots = false;
  bool no_initial_restructure = false;
};

Flow flow_of(const std::string& name) {
  if (name == "shear") return Flow::kShear;
  if (name == "strain") return Flow::kStrain;
  if (name == "planar") return Flow::kPlanar;
  return Flow::kNone;
}

int32_t asm_flow_of(Flow f) {
  switch (f) {
    case Flow::kShear:
      return ASM_FLOW_SHEAR;
    case Flow::kStrain:
      return ASM_FLOW_AXISYMMETRIC_STRAIN;
    case Flow::kPlanar:
      return ASM_FLOW_PLANAR_EXTENSION;
    case Flow::kNone:
      break;
  }
  return ASM_FLOW_NONE;
}

/// Small-deformation steady D of a drop (Taylor 1932; r = 1 + k x.E.x with
/// k = Ca (19 lambda + 16) / (8 (lambda + 1)), E the strain rate over G):
/// shear D = k/2, axisymmetric strain D = 3k/4, planar extension D = k.
double small_deformation_d(Flow f, double ca, double lambda) {
  const double k = ca * (19.0 * lambda + 16.0) / (8.0 * (lambda + 1.0));
  switch (f) {
    case Flow::kShear:
      return k / 2.0;
    case Flow::kStrain:
      return 0.75 * k;
    case Flow::kPlanar:
      return k;
    case Flow::kNone:
      break;
  }
  return 0.0;
}

/// Chaffey & Brenner (1967): inclination of the long axis in shear,
/// 45 deg - Ca (2 lambda + 3)(19 lambda + 16) / (80 (lambda + 1)) rad.
double small_deformation_angle_deg(double ca, double lambda) {
  return 45.0 -
         ca * (2.0 * lambda + 3.0) * (19.0 * lambda + 16.0) / (80.0 * (lambda + 1.0)) * 180.0 / kPi;
}

// ------------------------------------------------------------------ shape ---

/// Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations:
/// eigenvalues w[k] with unit eigenvectors v[.][k] (columns).
void symmetric_eigen(double a[3][3], double w[3], double v[3][3]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[i][j] = i == j ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= 1e-30 * diag || off == 0.0) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A <- A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // A <- J^T A
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int k = 0; k < 3; ++k) w[k] = a[k][k];
}

/// What timeseries.csv records about the mesh after a step.
struct Shape {
  double volume = 0.0;         ///< polyhedral volume, all drops
  double volume_smooth = 0.0;  ///< with the curvature correction, all drops
  double area = 0.0;
  double length = 0.0, breadth = 0.0, width = 0.0;  ///< equivalent ellipsoid
  double deformation = 0.0, angle_deg = 0.0;
  double length_extent = 0.0, breadth_extent = 0.0, deformation_extent = 0.0;
  double max_curvature = 0.0;
  double l_min = 0.0;
  std::array<double, 3> centroid{};
  std::array<double, 6> ellipsoid{};  ///< scaled_ellipsoid() (steady.hpp)
};

double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// Shape of surface 0 (the first drop) and the volumes of all: the equivalent
/// ellipsoid (same second moment of the enclosed volume, semi-axes
/// sqrt(5 mu_k / V) from the eigenvalues mu_k) gives length, breadth and the
/// angle; the vertex extent along its major and minor axes gives the
/// *_extent values. See docs/cli.md.
Shape analyse(const Mesh& mesh, Flow flow, const Params& params) {
  const std::vector<double> xyz = mesh.vertices();
  const std::vector<int32_t> tri = mesh.triangles();
  const std::vector<int32_t> sid = mesh.surface_ids();
  const size_t nv = xyz.size() / 3;
  Shape s;
  s.volume = mesh.volume();
  s.area = mesh.area();
  s.centroid = mesh.centroid(0);
  const double* c = s.centroid.data();

  std::vector<double> curv(2 * nv);
  check(asm_mesh_geometry(curv.data(), curv.size(), mesh.get(), params.get(),
                          ASM_GEOMETRY_CURVATURES));
  s.max_curvature = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < nv; ++i)
    if (sid[i] == 0) s.max_curvature = std::max(s.max_curvature, curv[2 * i + 1]);

  // Second moment about c of the volume of surface 0, by tetrahedra (c, a, b, d):
  // int x_i x_j dV = V/20 (sum_k p_ki p_kj + S_i S_j), S = sum_k p_k (p_0 = 0).
  double m2[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  double m1[3] = {0, 0, 0}, vol0 = 0.0, cap = 0.0;
  double l2min = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t < tri.size(); t += 3) {
    const size_t ia = static_cast<size_t>(tri[t]), ib = static_cast<size_t>(tri[t + 1]),
                 ic = static_cast<size_t>(tri[t + 2]);
    const double* x[3] = {&xyz[3 * ia], &xyz[3 * ib], &xyz[3 * ic]};
    double l2sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double* p = x[k];
      const double* q = x[(k + 1) % 3];
      const double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
      const double l2 = dot3(d, d);
      l2sum += l2;
      l2min = std::min(l2min, l2);
    }
    // The smooth surface bulges out of the flat triangle by the interpolation
    // error of a paraboloid of mean curvature H: |T| H (l1^2 + l2^2 + l3^2) / 24.
    const double e1[3] = {x[1][0] - x[0][0], x[1][1] - x[0][1], x[1][2] - x[0][2]};
    const double e2[3] = {x[2][0] - x[0][0], x[2][1] - x[0][1], x[2][2] - x[0][2]};
    const double cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                          e1[0] * e2[1] - e1[1] * e2[0]};
    const double tri_area = 0.5 * std::sqrt(dot3(cr, cr));
    const double mean_h = (curv[2 * ia] + curv[2 * ia + 1] + curv[2 * ib] + curv[2 * ib + 1] +
                           curv[2 * ic] + curv[2 * ic + 1]) /
                          6.0;
    cap += tri_area * mean_h * l2sum / 24.0;
    if (sid[ia] != 0) continue;
    double p[3][3];
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) p[k][i] = x[k][i] - c[i];
    const double v = (p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
                      p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
                      p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0])) /
                     6.0;
    double sum[3];
    for (int i = 0; i < 3; ++i) sum[i] = p[0][i] + p[1][i] + p[2][i];
    vol0 += v;
    for (int i = 0; i < 3; ++i) {
      m1[i] += v * sum[i] / 4.0;
      for (int j = 0; j < 3; ++j)
        m2[i][j] += v / 20.0 *
                    (p[0][i] * p[0][j] + p[1][i] * p[1][j] + p[2][i] * p[2][j] + sum[i] * sum[j]);
    }
  }
  s.volume_smooth = s.volume + cap;
  s.l_min = std::sqrt(l2min);
  // About the exact centroid of the polyhedron (c is the library's).
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m2[i][j] -= m1[i] * m1[j] / vol0;

  double w[3], e[3][3];
  symmetric_eigen(m2, w, e);
  double semi[3];
  for (int k = 0; k < 3; ++k) semi[k] = std::sqrt(std::max(0.0, 5.0 * w[k] / vol0));
  int il = 0, ib = 0, iw = 0;
  if (flow == Flow::kStrain) {
    // L, B: the largest and smallest of the three semi-axes.
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, [&](int a, int b) { return semi[a] > semi[b]; });
    il = order[0];
    iw = order[1];
    ib = order[2];
  } else {
    // L, B: the two principal axes in the flow plane x-y (the third one is
    // the one closest to z, the vorticity or neutral direction).
    iw = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(e[2][k]) > std::fabs(e[2][iw])) iw = k;
    il = (iw + 1) % 3;
    ib = (iw + 2) % 3;
    if (semi[ib] > semi[il]) std::swap(il, ib);
  }
  s.ellipsoid = scaled_ellipsoid(semi, e);
  s.length = semi[il];
  s.breadth = semi[ib];
  s.width = semi[iw];
  s.deformation = (s.length - s.breadth) / (s.length + s.breadth);
  const double major[3] = {e[0][il], e[1][il], e[2][il]};
  const double minor[3] = {e[0][ib], e[1][ib], e[2][ib]};
  if (flow == Flow::kStrain) {
    s.angle_deg = std::acos(std::min(1.0, std::fabs(major[2]))) * 180.0 / kPi;
  } else {
    double a = std::atan2(major[1], major[0]) * 180.0 / kPi;  // (-180, 180]
    if (a > 90.0) a -= 180.0;
    if (a <= -90.0) a += 180.0;
    s.angle_deg = a;
  }
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (size_t i = 0; i < nv; ++i) {
    if (sid[i] != 0) continue;
    const double d[3] = {xyz[3 * i] - c[0], xyz[3 * i + 1] - c[1], xyz[3 * i + 2] - c[2]};
    const double a = dot3(d, major), b = dot3(d, minor);
    lo[0] = std::min(lo[0], a);
    hi[0] = std::max(hi[0], a);
    lo[1] = std::min(lo[1], b);
    hi[1] = std::max(hi[1], b);
  }
  s.length_extent = 0.5 * (hi[0] - lo[0]);
  s.breadth_extent = 0.5 * (hi[1] - lo[1]);
  s.deformation_extent =
      (s.length_extent - s.breadth_extent) / (s.length_extent + s.breadth_extent);
  return s;
}

// ---------------------------------------------------------------- helpers ---

void make_directories(const std::string& dir) {
  std::string path;
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = dir.find('/', pos + 1);
    path = dir.substr(0, pos);
    if (path.empty()) continue;
    if (mkdir(path.c_str(), 0777) != 0 && errno != EEXIST)
      throw CommandError("cannot create the output directory '" + path +
                         "': " + std::strerror(errno));
  }
  struct stat st {};
  if (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw CommandError("'" + dir + "' is not a directory");
}

bool is_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// Runs argv[0] (searched on PATH) with stdin and stdout on /dev/null (and
/// stderr too when quiet); returns its exit status (-1 if it could not run).
int run_program(const std::vector<std::string>& args, bool quiet) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int null = open("/dev/null", O_RDWR);
    if (null >= 0) {
      dup2(null, STDIN_FILENO);
      dup2(null, STDOUT_FILENO);
      if (quiet) dup2(null, STDERR_FILENO);
    }
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string python_program() {
  const char* env = std::getenv("ASMESH_PYTHON");
  if (env && *env) return env;
  // Debian's python3 has matplotlib; a pyenv or venv python3 on PATH may not.
  if (access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

/// The directory holding plot_mesh.py and plot_timeseries.py: $ASMESH_TOOLS_DIR,
/// the installed share/asmesh next to the tool, or the source tree's tools/.
std::string tools_directory() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("ASMESH_TOOLS_DIR")) candidates.emplace_back(env);
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<size_t>(n));
    dir = dir.substr(0, dir.find_last_of('/'));
    candidates.push_back(dir + "/../share/asmesh");
  }
  candidates.emplace_back(ASMESH_CLI_TOOLS_DIR);
  for (const std::string& d : candidates)
    if (!d.empty() && is_file(d + "/plot_timeseries.py") && is_file(d + "/plot_mesh.py")) return d;
  return "";
}

void warn(const std::string& message) {
  std::cerr << "asmesh: warning: " << one_line(message) << std::endl;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string scientific(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// One row of timeseries.csv.
struct Row {
  int64_t step = 0;
  double time = 0, dt = 0;
  int64_t vertices = 0;
  Shape shape;
  double volume_change = 0, volume_change_polyhedron = 0;
  int64_t iterations = 0;
  double residual = 0, max_speed = 0;
  int64_t added = 0, removed = 0, flips = 0;
  int converged = 1;
  double seconds_velocity = 0, seconds_restructure = 0;
  double seconds = 0;
};

const char* const kCsvHeader =
    "step,time,dt,vertices,deformation,length,breadth,width,angle_deg,deformation_extent,"
    "length_extent,breadth_extent,volume,volume_smooth,volume_change,volume_change_polyhedron,"
    "area,max_curvature,l_min,iterations,residual,max_speed,nodes_added,nodes_removed,flips,"
    "restructure_converged,seconds_velocity,seconds_restructure,seconds";

void write_row(std::FILE* f, const Row& r) {
  const Shape& s = r.shape;
  std::fprintf(f,
               "%lld,%.17g,%.17g,%lld,%.10g,%.10g,%.10g,%.10g,%.8g,%.10g,%.10g,%.10g,%.12g,%.12g,"
               "%.6e,%.6e,%.12g,%.8g,%.8g,%lld,%.3e,%.8g,%lld,%lld,%lld,%d,%.4f,%.4f,%.4f\n",
               static_cast<long long>(r.step), r.time, r.dt, static_cast<long long>(r.vertices),
               s.deformation, s.length, s.breadth, s.width, s.angle_deg, s.deformation_extent,
               s.length_extent, s.breadth_extent, s.volume, s.volume_smooth, r.volume_change,
               r.volume_change_polyhedron, s.area, s.max_curvature, s.l_min,
               static_cast<long long>(r.iterations), r.residual, r.max_speed,
               static_cast<long long>(r.added), static_cast<long long>(r.removed),
               static_cast<long long>(r.flips), r.converged, r.seconds_velocity,
               r.seconds_restructure, r.seconds);
  std::fflush(f);
}

/// The run: everything a subcommand callback needs after parsing.
class Simulation {
 public:
  Simulation(const SimulateOptions& o, const CLI::App& sub)
      : o_(o), sub_(sub), steady_(o.steady_window) {}
  void run();

 private:
  void setup();
  void write_frame(const Row& r);
  void record(const Row& r);
  void progress(const Row& r, bool final);
  Json summary(const Row& r) const;
  void pictures(const Row& r);
  std::string path(const std::string& name) const { return o_.output + "/" + name; }

  const SimulateOptions& o_;
  const CLI::App& sub_;
  Flow flow_ = Flow::kShear;
  Params params_;
  Params draco_params_;
  Mesh mesh_;
  asm_velocity* velocity_ = nullptr;
  asm_series* series_ = nullptr;
  std::FILE* csv_ = nullptr;
  int frames_ = 0;
  int64_t last_frame_step_ = -1;
  double volume0_ = 0, volume0_smooth_ = 0;
  SteadyMonitor steady_;
  double rate_ = std::numeric_limits<double>::infinity();
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_progress_;
  bool tty_ = false;
  std::string stop_reason_;

 public:
  ~Simulation() {
    asm_velocity_destroy(velocity_);
    asm_series_destroy(series_);
    if (csv_) std::fclose(csv_);
  }
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
};

void Simulation::setup() {
  const auto given = [&](const char* name) { return sub_.count(name) > 0; };
  flow_ = flow_of(o_.flow);
  if (given("--t-end") && given("--steady"))
    throw CommandError("--t-end and --steady exclude each other", kExitUsage);
  if (!given("--t-end") && !given("--steady") && !given("--max-steps"))
    throw CommandError("give --t-end T, --steady TOL or --max-steps N", kExitUsage);
  if (given("--t-end") && !(o_.t_end > 0 && std::isfinite(o_.t_end)))
    throw CommandError("--t-end must be a positive time", kExitUsage);
  if (given("--steady") && !(o_.steady > 0 && std::isfinite(o_.steady)))
    throw CommandError("--steady must be a positive rate", kExitUsage);
  if (!(o_.steady_window > 0 && std::isfinite(o_.steady_window)))
    throw CommandError("--steady-window must be a positive time", kExitUsage);
  if (!(o_.t_max > 0 && std::isfinite(o_.t_max)))
    throw CommandError("--t-max must be a positive time", kExitUsage);
  if (!(o_.ca >= 0 && std::isfinite(o_.ca)))
    throw CommandError("--ca must be a finite number >= 0", kExitUsage);
  if (!(o_.lambda > 0 && std::isfinite(o_.lambda)))
    throw CommandError("--lambda must be a finite number > 0", kExitUsage);
  if (o_.every < 0) throw CommandError("--every must be >= 0", kExitUsage);
  if (o_.max_steps < 0) throw CommandError("--max-steps must be >= 0", kExitUsage);
  if (!(o_.dt >= 0 && std::isfinite(o_.dt)))
    throw CommandError("--dt must be a finite number >= 0 (0 = automatic)", kExitUsage);
  if (given("--input") && given("--level"))
    throw CommandError("--level applies to the initial sphere only, not to --input", kExitUsage);
  if (given("--steady-window") && !given("--steady"))
    throw CommandError("--steady-window applies to --steady only", kExitUsage);
  if (o_.threads < 0) throw CommandError("--threads must be >= 0", kExitUsage);

  params_.set_double(ASM_PARAM_ALPHA, o_.alpha);
  params_.set_double(ASM_PARAM_TIME_STEP_FACTOR, o_.dt_factor);
  params_.set_double(ASM_PARAM_BEM_TOLERANCE, o_.bem_tolerance);
  params_.set_int(ASM_PARAM_NORMAL_VELOCITY, o_.full_velocity ? 0 : 1);
  params_.set_int(ASM_PARAM_MAX_THREADS, o_.threads);
  draco_params_.set_int(ASM_PARAM_DRACO_BITS, o_.draco_bits);

  if (o_.input.empty())
    check_argument(asm_mesh_create_sphere(mesh_.out(), o_.level, 1.0, nullptr));
  else
    mesh_ = Mesh::read(o_.input);
  check(asm_mesh_set_time(mesh_.get(), 0.0));

  double grad[9];
  check(asm_flow_gradient(grad, asm_flow_of(flow_)));
  check_argument(asm_velocity_create_drops(&velocity_, flow_ == Flow::kNone ? nullptr : grad, o_.ca,
                                           o_.lambda));
  make_directories(o_.output);
}

void Simulation::write_frame(const Row& r) {
  if (last_frame_step_ == r.step) return;
  check(asm_mesh_set_metadata(mesh_.get(), "time", number(r.time).c_str()));
  check(asm_mesh_set_metadata(mesh_.get(), "step", std::to_string(r.step).c_str()));
  check(asm_series_write(series_, mesh_.get(), r.time));
  char name[64];
  std::snprintf(name, sizeof name, "drop_%06d.drc", frames_);
  mesh_.write(path(name), draco_params_);
  ++frames_;
  last_frame_step_ = r.step;
}

void Simulation::record(const Row& r) {
  write_row(csv_, r);
  if (o_.steady > 0) rate_ = steady_.add(r.time, r.shape.deformation, r.shape.ellipsoid);
}

void Simulation::progress(const Row& r, bool final) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!final && std::chrono::duration<double>(now - last_progress_).count() < 0.2) return;
  last_progress_ = now;
  std::string line = "\rt " + fixed(r.time, 3) + "  step " + std::to_string(r.step) + "  N " +
                     std::to_string(r.vertices) + "  D " + fixed(r.shape.deformation, 4) +
                     "  angle " + fixed(r.shape.angle_deg, 1) + "  dV/V " +
                     scientific(r.volume_change);
  if (o_.steady > 0 && std::isfinite(rate_)) line += "  rate " + scientific(rate_);
  line += "  " + fixed(r.seconds, 0) + " s   ";
  std::fputs(line.c_str(), stderr);
  if (final) std::fputs("\n", stderr);
  std::fflush(stderr);
}

Json Simulation::summary(const Row& r) const {
  Json j;
  j["flow"] = o_.flow;
  j["ca"] = o_.ca;
  j["lambda"] = o_.lambda;
  j["alpha"] = o_.alpha;
  j["time"] = r.time;
  j["steps"] = r.step;
  j["vertices"] = r.vertices;
  j["deformation"] = r.shape.deformation;
  j["length"] = r.shape.length;
  j["breadth"] = r.shape.breadth;
  j["width"] = r.shape.width;
  j["angle_deg"] = r.shape.angle_deg;
  j["deformation_extent"] = r.shape.deformation_extent;
  j["length_extent"] = r.shape.length_extent;
  j["breadth_extent"] = r.shape.breadth_extent;
  j["max_curvature"] = r.shape.max_curvature;
  j["volume"] = r.shape.volume;
  j["volume_change"] = r.volume_change;
  j["volume_change_polyhedron"] = r.volume_change_polyhedron;
  j["small_deformation_d"] = small_deformation_d(flow_, o_.ca, o_.lambda);
  if (flow_ == Flow::kShear)
    j["small_deformation_angle_deg"] = small_deformation_angle_deg(o_.ca, o_.lambda);
  if (o_.steady > 0) {
    j["steady"] = stop_reason_ == "steady";
    j["steady_tolerance"] = o_.steady;
    j["steady_window"] = o_.steady_window;
    j["rate"] = std::isfinite(rate_) ? Json(rate_) : Json(nullptr);
    const double dd = steady_.deformation_rate();
    j["deformation_rate"] = std::isfinite(dd) ? Json(dd) : Json(nullptr);
  }
  const bool bounded_by_steps = sub_.count("--t-end") == 0 && o_.steady <= 0;
  j["converged"] = stop_reason_ == "steady" || stop_reason_ == "t_end" ||
                   (stop_reason_ == "max_steps" && bounded_by_steps);
  j["stop"] = stop_reason_;
  j["frames"] = frames_;
  j["output"] = o_.output;
  j["seconds"] = r.seconds;
  return j;
}

void Simulation::pictures(const Row& r) {
  if (o_.no_plots) return;
  const std::string tools = tools_directory();
  const std::string py = python_program();
  if (tools.empty()) {
    warn("plot_timeseries.py and plot_mesh.py not found (set ASMESH_TOOLS_DIR): no pictures");
    return;
  }
  if (run_program({py, "-c", "import matplotlib, numpy"}, true) != 0) {
    warn(py + " with numpy and matplotlib is missing (Debian: python3-matplotlib): no pictures");
    return;
  }
  const std::string lam = number(o_.lambda), ca = number(o_.ca);
  std::vector<std::string> ts = {
      py,
      tools + "/plot_timeseries.py",
      path("timeseries.csv"),
      "-o",
      path("deformation.png"),
      "--title",
      o_.flow + " flow, Ca = " + ca + ", lambda = " + lam + ", alpha = " + number(o_.alpha)};
  if (flow_ != Flow::kNone) {
    ts.push_back("--theory");
    ts.push_back(number(small_deformation_d(flow_, o_.ca, o_.lambda)));
    if (flow_ == Flow::kShear) {
      ts.push_back("--theory-angle");
      ts.push_back(number(small_deformation_angle_deg(o_.ca, o_.lambda)));
    }
  }
  if (run_program(ts, false) != 0) warn("plot_timeseries.py failed: no deformation.png");
  // Shear and planar flows: look down the z axis onto the flow plane x-y;
  // axisymmetric strain: from the side, z up.
  const bool plane = flow_ != Flow::kStrain;
  const std::vector<std::string> mp = {
      py,
      tools + "/plot_mesh.py",
      path("final.ply"),
      "-o",
      path("shape.png"),
      "--closeup",
      "--elev",
      plane ? "90" : "0",
      "--azim",
      "-90",
      "--title",
      o_.flow + ", Ca = " + ca + ", lambda = " + lam + ": t = " + fixed(r.time, 2) +
          ", D = " + fixed(r.shape.deformation, 4) + ", N = " + std::to_string(r.vertices)};
  if (run_program(mp, false) != 0) warn("plot_mesh.py failed: no shape.png");
}

void Simulation::run() {
  setup();
  start_ = std::chrono::steady_clock::now();
  tty_ = isatty(STDERR_FILENO) != 0;
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  };

  if (!o_.no_initial_restructure) {
    asm_restructure_report rr;
    std::memset(&rr, 0, sizeof rr);
    rr.struct_size = sizeof rr;
    const asm_status st = asm_restructure(mesh_.get(), params_.get(), &rr);
    if (st == ASM_E_NOT_CONVERGED)
      warn("the initial restructuring reached its pass cap; continuing");
    else
      check(st);
  }

  check(asm_series_create(&series_, o_.output.c_str(), "drop"));
  csv_ = std::fopen(path("timeseries.csv").c_str(), "w");
  if (!csv_)
    throw CommandError("cannot write '" + path("timeseries.csv") + "': " + std::strerror(errno));
  std::fprintf(csv_, "%s\n", kCsvHeader);

  Row row;
  row.shape = analyse(mesh_, flow_, params_);
  row.vertices = static_cast<int64_t>(mesh_.vertex_count());
  volume0_ = row.shape.volume;
  volume0_smooth_ = row.shape.volume_smooth;
  row.seconds = elapsed();
  record(row);
  write_frame(row);

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  const bool has_t_end = sub_.count("--t-end") > 0;
  const double t_end = has_t_end ? o_.t_end : o_.t_max;
  std::string error;
  int error_code = 0;
  while (true) {
    const double t = row.time;
    if (o_.steady > 0 && rate_ < o_.steady) {
      stop_reason_ = "steady";
      break;
    }
    if (t >= t_end * (1.0 - 1e-12)) {
      stop_reason_ = has_t_end ? "t_end" : "t_max";
      break;
    }
    if (row.step >= o_.max_steps) {
      stop_reason_ = "max_steps";
      break;
    }
    if (g_stop) {
      stop_reason_ = "interrupted";
      break;
    }
    if (!(row.shape.l_min > 0.0)) {
      error = "the mesh has an edge of length 0 at step " + std::to_string(row.step) +
              ", t = " + number(t) + " (largest curvature " + number(row.shape.max_curvature) +
              "): it degenerated; no step can follow";
      error_code = kExitFailure;
      stop_reason_ = "error";
      break;
    }
    // The library's automatic step (dt = 0) is dt-factor * l_min; the last
    // step is shortened to land on t_end (or t_max).
    double dt = o_.dt > 0 ? o_.dt : o_.dt_factor * row.shape.l_min;
    const bool lands = !(t + dt < t_end);
    if (lands)
      dt = t_end - t;
    else if (o_.dt <= 0)
      dt = 0.0;
    asm_step_report rep;
    std::memset(&rep, 0, sizeof rep);
    rep.struct_size = sizeof rep;
    const asm_status st = asm_step(mesh_.get(), params_.get(), velocity_, dt, &rep);
    if (st != ASM_OK) {
      error = std::string(asm_status_string(st)) + " at step " + std::to_string(row.step + 1) +
              ", t = " + number(t) + ": " + asm_last_error();
      error_code = kExitFailure;
      stop_reason_ = "error";
      break;
    }
    Row next;
    next.step = row.step + 1;
    if (lands) check(asm_mesh_set_time(mesh_.get(), t_end));
    check(asm_mesh_time(&next.time, mesh_.get()));
    next.dt = rep.dt;
    next.vertices = rep.vertices;
    next.shape = analyse(mesh_, flow_, params_);
    next.volume_change = next.shape.volume_smooth / volume0_smooth_ - 1.0;
    next.volume_change_polyhedron = next.shape.volume / volume0_ - 1.0;
    next.iterations = rep.iterations;
    next.residual = rep.residual;
    next.max_speed = rep.max_speed;
    next.added = rep.nodes_added;
    next.removed = rep.nodes_removed;
    next.flips = rep.flips;
    next.converged = rep.restructure_converged;
    next.seconds_velocity = rep.seconds_velocity;
    next.seconds_restructure = rep.seconds_restructure;
    next.seconds = elapsed();
    row = next;
    record(row);
    if (o_.every > 0 && row.step % o_.every == 0) write_frame(row);
    progress(row, false);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  row.seconds = elapsed();
  progress(row, true);

  write_frame(row);
  mesh_.write(path("final.ply"), draco_params_);
  mesh_.write(path("final.drc"), draco_params_);
  std::fclose(csv_);
  csv_ = nullptr;
  Json j = summary(row);
  if (!error.empty()) j["error"] = one_line(error);
  {
    std::ofstream f(path("summary.json"));
    f << j.dump(2) << "\n";
    if (!f) throw CommandError("cannot write '" + path("summary.json") + "'");
  }
  pictures(row);

  if (error_code != 0) throw CommandError(error, error_code);
  if (stop_reason_ == "interrupted")
    throw CommandError("interrupted at t = " + number(row.time) + " (step " +
                           std::to_string(row.step) + "); outputs written to " + o_.output,
                       kExitInterrupted);

  if (o_.json) {
    std::cout << j.dump(2, ' ', false, Json::error_handler_t::replace) << std::endl;
  } else {
    std::printf("%s flow, Ca = %s, lambda = %s, alpha = %s: %s after %lld steps, t = %.6g\n",
                o_.flow.c_str(), number(o_.ca).c_str(), number(o_.lambda).c_str(),
                number(o_.alpha).c_str(), stop_reason_.c_str(), static_cast<long long>(row.step),
                row.time);
    std::printf("vertices     %lld\n", static_cast<long long>(row.vertices));
    std::printf("deformation  D = %.6f (equivalent ellipsoid; from the extent %.6f)\n",
                row.shape.deformation, row.shape.deformation_extent);
    if (flow_ != Flow::kNone)
      std::printf("             small-deformation theory D = %.6f\n",
                  small_deformation_d(flow_, o_.ca, o_.lambda));
    std::printf("axes         L = %.6f, B = %.6f, W = %.6f; angle %.3f deg\n", row.shape.length,
                row.shape.breadth, row.shape.width, row.shape.angle_deg);
    std::printf("volume       change %.3e (smooth surface), %.3e (polyhedron)\n", row.volume_change,
                row.volume_change_polyhedron);
    std::printf("curvature    max %.4g\n", row.shape.max_curvature);
    if (o_.steady > 0)
      std::printf(
          "steady       rate %.3g (|dD/dt| %.3g) over the last %.4g time units (tolerance %.3g)\n",
          rate_, steady_.deformation_rate(), o_.steady_window, o_.steady);
    std::printf("wall time    %.1f s\n", row.seconds);
    std::printf(
        "wrote %s/: drop.pvd, %d frames (.vtp, .drc), final.ply, final.drc, "
        "timeseries.csv, summary.json\n",
        o_.output.c_str(), frames_);
  }
  if (stop_reason_ == "t_max" || (stop_reason_ == "max_steps" && (has_t_end || o_.steady > 0))) {
    std::string goal = o_.steady > 0 ? "no steady state (rate " +
                                           (std::isfinite(rate_) ? number(rate_) : "n/a") + " > " +
                                           number(o_.steady) + ")"
                                     : "t_end = " + number(o_.t_end) + " not reached";
    throw CommandError(goal + " by t = " + number(row.time) + " after " + std::to_string(row.step) +
                           " steps (" + (stop_reason_ == "t_max" ? "--t-max" : "--max-steps") + ")",
                       kExitNotReached);
  }
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  SimulateOptions& o = *opts;
  CLI::App* sub = app.add_subcommand(
      "simulate", "Drops in shear, strain or planar flow by boundary integrals (asm_step)");
  sub->footer(
      "Time-steps eq. (17)-(18) of the paper (Heun, dt = dt-factor * l_min) and restructures\n"
      "the mesh after every step. Stops at --t-end, at a steady state (--steady: D and the\n"
      "drop's equivalent ellipsoid change by less than TOL per unit time over the last\n"
      "--steady-window time units) or at --max-steps / --t-max. Units:\n"
      "lengths in drop radii, time in mu a / sigma. Writes into --output: drop.pvd with\n"
      "drop_NNNNNN.vtp and .drc frames, final.ply, final.drc, timeseries.csv, summary.json,\n"
      "deformation.png and shape.png (via /usr/bin/python3 and tools/plot_*.py).\n"
      "Exit status: 0 done, 1 failure (input or a step), 2 bad command line, 3 goal not\n"
      "reached within --max-steps/--t-max, 130 interrupted. Details: docs/cli.md.\n");
  sub->add_option("--input", o.input, "Initial mesh (one or more drops); default a unit sphere")
      ->type_name("MESH");
  sub->add_option("--level", o.level, "Subdivision level of the initial icosahedral sphere")
      ->type_name("K");
  sub->add_option("--flow", o.flow,
                  "Imposed flow (strain rate 1, times Ca): shear u = (y, 0, 0), strain "
                  "(u_r, u_z) = (-r/2, z), planar u = (x, -y, 0), none")
      ->check(CLI::IsMember({"shear", "strain", "planar", "none"}));
  sub->add_option("--ca", o.ca, "Capillary number Ca = mu a G / sigma")->type_name("X");
  sub->add_option("--lambda", o.lambda, "Viscosity ratio (drop / outer fluid)")->type_name("Y");
  sub->add_option("--alpha", o.alpha, "Mesh resolution alpha of eq. (3)")->type_name("A");
  sub->add_option("--t-end", o.t_end, "Run to this time")->type_name("T");
  sub->add_option("--steady", o.steady,
                  "Run until D and the equivalent ellipsoid (semi-axis tensor over its mean "
                  "semi-axis) change by less than TOL per unit time (see --steady-window)")
      ->type_name("TOL");
  sub->add_option("--steady-window", o.steady_window,
                  "--steady: time window W; the least-squares slopes of D(t) and of the six "
                  "ellipsoid components over [t-W, t] and over both halves must be below TOL")
      ->type_name("W");
  sub->add_option("--t-max", o.t_max, "--steady: give up at this time (exit status 3)")
      ->type_name("T");
  sub->add_option("--max-steps", o.max_steps,
                  "At most this many steps (exit status 3 if --t-end or --steady is not "
                  "reached by then)")
      ->type_name("N");
  sub->add_option("--dt-factor", o.dt_factor, "C in the automatic step dt = C l_min")
      ->type_name("C");
  sub->add_option("--dt", o.dt, "Fixed time step instead (0 = automatic)")->type_name("DT");
  sub->add_option("--output", o.output, "Output directory (created)")->type_name("DIR");
  sub->add_option("--every", o.every, "Write a frame every K steps (0: first and last only)")
      ->type_name("K");
  sub->add_option("--draco-bits", o.draco_bits,
                  "Draco frames: 0 exact, 8..24 quantized to that many bits")
      ->type_name("BITS");
  sub->add_option("--bem-tolerance", o.bem_tolerance,
                  "Relative residual of the drop solver (lambda != 1)");
  sub->add_option("--threads", o.threads, "OpenMP thread cap (0: OMP_NUM_THREADS)")->type_name("N");
  sub->add_flag("--full-velocity", o.full_velocity,
                "Move nodes with the full velocity u instead of n (n . u)");
  sub->add_flag("--no-initial-restructure", o.no_initial_restructure,
                "Start from the input mesh as it is (default: restructure it first)");
  sub->add_flag("--no-plots", o.no_plots, "Do not draw deformation.png and shape.png");
  sub->add_flag("--json", o.json, "Print one JSON object at the end (keys: docs/cli.md)");
  sub->callback([opts, sub] {
    Simulation s(*opts, *sub);
    s.run();
  });
}

}  // namespace asmcli
