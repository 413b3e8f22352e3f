#include "core/params.hpp"

#include <cmath>

#include "core/error.hpp"

namespace asmesh {

namespace {

// Defaults are the paper's (Sec. 2, Appendix A.1.1) where it gives them.
constexpr ParamSpec kSpecs[] = {
    {ASM_PARAM_ALPHA, "alpha", ASM_PARAM_TYPE_DOUBLE, 0.2, 1e-3, 2.0,
     "resolution constant alpha of eq. (3)"},
    {ASM_PARAM_MAX_LENGTH, "max_length", ASM_PARAM_TYPE_DOUBLE, 0.0, 0.0, 1e12,
     "global length scale L0 of eq. (5); 0 = volume-equivalent radius of each surface"},
    {ASM_PARAM_EPSILON, "epsilon", ASM_PARAM_TYPE_DOUBLE, 0.05, 1e-6, 1.0,
     "equilibration parameter epsilon of eq. (11)"},
    {ASM_PARAM_RELAX_STEP, "relax_step", ASM_PARAM_TYPE_DOUBLE, 0.25, 1e-3, 0.5,
     "relaxation step of eq. (9), Appendix A.1.1"},
    {ASM_PARAM_GAP_COEFFICIENT, "gap_coefficient", ASM_PARAM_TYPE_DOUBLE, 0.0, 0.0, 100.0,
     "c2 of eq. (7); 0 disables the gap length scale"},
    {ASM_PARAM_MAX_PASSES, "max_passes", ASM_PARAM_TYPE_INT, 100, 1, 1e6,
     "cap on restructuring passes"},
    {ASM_PARAM_MAX_THREADS, "max_threads", ASM_PARAM_TYPE_INT, 0, 0, 4096,
     "cap on OpenMP threads inside a call; 0 = the host's setting"},
    {ASM_PARAM_MAX_VERTICES, "max_vertices", ASM_PARAM_TYPE_INT, 2e7, 4, 2e8,
     "cap on the vertex count of any mesh read, created or refined"},
    {ASM_PARAM_DRACO_BITS, "draco_bits", ASM_PARAM_TYPE_INT, 0, 0, 24,
     "Draco position quantization bits; 0 = exact (lossless) encoding; else 8..24"},
    {ASM_PARAM_DRACO_SPEED, "draco_speed", ASM_PARAM_TYPE_INT, 5, 0, 10,
     "Draco encoder speed: 0 = best compression, 10 = fastest"},
    {ASM_PARAM_PLY_ASCII, "ply_ascii", ASM_PARAM_TYPE_INT, 0, 0, 1,
     "1 = write PLY as ASCII, 0 = binary little-endian"},
    // Time stepping (docs/evolve.md has the measurements behind these).
    // C = 0.5: explicit Heun on the capillary problem is stable up to
    // C ~ 2 (1 + lambda) (measured: 2.25 at lambda = 0.01, 2 to 2.5 at 0.1, 4
    // at 1, 24 at 10), so 0.5 keeps a factor 4 at any lambda; its time error
    // (0.04 % in a relaxation rate) is far below the O(1/N) spatial error.
    {ASM_PARAM_TIME_STEP_FACTOR, "time_step_factor", ASM_PARAM_TYPE_DOUBLE, 0.5, 1e-6, 100.0,
     "C of the automatic time step dt = C l_min (Sec. 4.1.1), in units of mu/sigma; stable "
     "up to about 2 (1 + lambda)"},
    {ASM_PARAM_BEM_TOLERANCE, "bem_tolerance", ASM_PARAM_TYPE_DOUBLE, 1e-8, 1e-15, 0.1,
     "relative residual at which the drop solver's iteration stops"},
    {ASM_PARAM_BEM_MAX_ITERATIONS, "bem_max_iterations", ASM_PARAM_TYPE_INT, 200, 1, 1e5,
     "cap on the drop solver's iterations per velocity evaluation"},
    // Normal velocity by default: the shape evolves the same, and in shear
    // the remesher then does about 25 % fewer additions, 40 % fewer removals
    // and half the flips (tank-treading no longer drags the nodes around).
    {ASM_PARAM_NORMAL_VELOCITY, "normal_velocity", ASM_PARAM_TYPE_INT, 1, 0, 1,
     "1 = asm_step moves nodes with the normal velocity component only; 0 = full velocity"},
    // Off by default: a drop's surface is smooth, and a tip that outruns the
    // mesh must be refined, not kept (docs/remesher.md, "Sharp features").
    {ASM_PARAM_FEATURES, "features", ASM_PARAM_TYPE_INT, 0, 0, 1,
     "1 = asm_restructure keeps the nodes its fits do not resolve (sharp edges, corners, cone "
     "points of CAD or scanned input) in place; 0 = such input is refined or refused"},
    // 0.25 by default: refinements keep no Nc 5-7 pairs of their additions
    // (docs/remesher.md, "Valence band"); 0 is the paper's criterion.
    {ASM_PARAM_VALENCE_BAND, "valence_band", ASM_PARAM_TYPE_DOUBLE, 0.25, 0.0, 1.0,
     "offset in the margin (s1 + s2 - l) / l of reconnection criterion (A.1) in favour of "
     "flips that move the valences of their four nodes towards 6; 0 = (A.1) alone"},
};

}  // namespace

const ParamSpec* param_spec(std::int32_t key) {
  for (const ParamSpec& s : kSpecs)
    if (s.key == key) return &s;
  return nullptr;
}

Params::Params() {
  for (const ParamSpec& s : kSpecs) v_[static_cast<std::size_t>(s.key)] = s.def;
}

void Params::set(std::int32_t key, double value, std::int32_t type_used) {
  const ParamSpec* s = param_spec(key);
  if (!s) fail(ASM_E_INVALID_ARGUMENT, "unknown parameter key ", key);
  if (s->type != type_used)
    fail(ASM_E_INVALID_ARGUMENT, "parameter '", s->name, "' holds ",
         s->type == ASM_PARAM_TYPE_INT ? "an integer: use asm_params_set_int"
                                       : "a double: use asm_params_set_double");
  if (!(value >= s->min && value <= s->max))
    fail(ASM_E_INVALID_ARGUMENT, "parameter '", s->name, "' = ", value, " is outside its bounds [",
         s->min, ", ", s->max, "]");
  if (key == ASM_PARAM_DRACO_BITS && value > 0 && value < 8)
    fail(ASM_E_INVALID_ARGUMENT, "parameter 'draco_bits' = ", value,
         " must be 0 (exact) or between 8 and 24");
  v_[static_cast<std::size_t>(key)] = value;
}

const Params& default_params() {
  static const Params p;
  return p;
}

}  // namespace asmesh
