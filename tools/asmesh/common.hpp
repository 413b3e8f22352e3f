// Shared pieces of the asmesh command-line tool: RAII handles over the public
// C API, the error type every subcommand throws, and helpers for options that
// several subcommands share. The tool uses include/asmesh/asmesh.h only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

#include "asmesh/asmesh.h"

namespace asmcli {

/// Exit statuses of the tool (docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,  ///< bad input or files: the library refused them
  kExitUsage = 2,    ///< bad command line (CLI11's errors, values out of range)
};

/// The error every subcommand throws: a one-line message and an exit status.
/// Derived from CLI::Error so that main() handles it with CLI11's own errors.
class CommandError : public CLI::Error {
 public:
  explicit CommandError(const std::string& message, int exit_code = kExitFailure)
      : CLI::Error("CommandError", message, exit_code) {}
};

/// Throws CommandError carrying asm_last_error() unless status is ASM_OK.
void check(asm_status status, int exit_code = kExitFailure);

/// Like check(), but statuses that come from values the user typed
/// (ASM_E_INVALID_ARGUMENT, ASM_E_LIMIT) count as usage errors (exit 2).
void check_argument(asm_status status);

/// Owns an asm_params (never null once constructed).
class Params {
 public:
  Params();
  ~Params() { asm_params_destroy(p_); }
  Params(const Params&) = delete;
  Params& operator=(const Params&) = delete;

  const asm_params* get() const { return p_; }
  /// Sets an integer key; an out-of-range value is a usage error whose message
  /// (from the library) names the parameter and its bounds.
  void set_int(int32_t key, int64_t value);
  void set_double(int32_t key, double value);

 private:
  asm_params* p_ = nullptr;
};

/// Owns an asm_mesh (move-only; null when empty).
class Mesh {
 public:
  Mesh() = default;
  explicit Mesh(asm_mesh* m) : m_(m) {}
  ~Mesh() { asm_mesh_destroy(m_); }
  Mesh(Mesh&& o) noexcept : m_(o.m_) { o.m_ = nullptr; }
  Mesh& operator=(Mesh&& o) noexcept;
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;

  asm_mesh* get() const { return m_; }
  /// Frees the mesh held and returns the slot for an asm_*(&out, ...) call.
  asm_mesh** out();

  /// Reads a file (format from its extension) with default parameters.
  static Mesh read(const std::string& path);
  /// Writes to a file (format from its extension).
  void write(const std::string& path, const Params& params) const;

  size_t vertex_count() const;
  size_t triangle_count() const;
  size_t surface_count() const;
  double area(int32_t surface = ASM_ALL_SURFACES) const;
  double volume(int32_t surface = ASM_ALL_SURFACES) const;
  std::array<double, 3> centroid(int32_t surface = ASM_ALL_SURFACES) const;
  std::vector<double> vertices() const;       ///< 3 per vertex
  std::vector<int32_t> triangles() const;     ///< 3 per triangle
  std::vector<int32_t> surface_ids() const;   ///< 1 per vertex

 private:
  asm_mesh* m_ = nullptr;
};

/// Options every subcommand that writes a mesh accepts.
struct OutputOptions {
  std::string path;
  int quantization = 0;
  bool ascii = false;
};

/// Adds OUT (positional), --quantization and --ascii to a subcommand.
void add_output_options(CLI::App* sub, OutputOptions& o);

/// Checks the options against the output's extension and builds the params.
void write_output(const Mesh& mesh, const OutputOptions& o);

/// Prints "wrote PATH: V vertices, T triangles, B bytes" on stdout.
void report_written(const Mesh& mesh, const std::string& path);

/// A CLI11 validator for "X,Y,Z" (three finite numbers).
CLI::Validator triple_validator(bool positive);

/// Parses "X,Y,Z" (already validated by triple_validator).
std::array<double, 3> parse_triple(const std::string& text);

/// Lower-case extension of a path without the dot ("" if none).
std::string extension_of(const std::string& path);

/// Size of a file in bytes, or -1 if it cannot be found.
long long file_size(const std::string& path);

/// Replaces line breaks so that a message stays on one line.
std::string one_line(std::string text);

// Subcommand registration, one per file (info.cpp, generate.cpp, convert.cpp).
void register_info(CLI::App& app);
void register_generate(CLI::App& app);
void register_convert(CLI::App& app);
void register_simulate(CLI::App& app);  // simulate.cpp
void register_remesh(CLI::App& app);    // remesh.cpp

/// asm_mesh_quality of a mesh at the params' alpha (remesh.cpp).
asm_quality mesh_quality(const Mesh& mesh, const Params& params);
/// The quality keys of `remesh --json` and `info --alpha --json`: alpha,
/// edge_ratio_mean/_std/_min/_max, energy, target_nodes (docs/cli.md).
void add_quality_keys(nlohmann::ordered_json& j, const asm_quality& q, double alpha);

}  // namespace asmcli
