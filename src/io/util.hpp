// Small helpers shared by the readers and writers of src/io: whole-file
// reading, buffered output that never leaves a half-written file behind,
// exact number formatting and strict number parsing, line/token scanning and
// the messages that name a file and line.
#pragma once

#include <locale.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/mesh_data.hpp"

namespace asmesh::io::detail {

// ------------------------------------------------------------------ files ---

struct FileCloser {
  void operator()(std::FILE* f) const noexcept {
    if (f) std::fclose(f);
  }
};

/// The whole (regular) file as bytes. ASM_E_IO if it cannot be opened or
/// read.
inline std::string read_file_bytes(const std::string& path) {
  std::FILE* raw = std::fopen(path.c_str(), "rb");
  if (!raw) fail(ASM_E_IO, "cannot open '", path, "': ", std::strerror(errno));
  std::unique_ptr<std::FILE, FileCloser> file(raw);
  struct stat st {};
  if (fstat(fileno(raw), &st) != 0)
    fail(ASM_E_IO, "cannot read '", path, "': ", std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(ASM_E_IO, "cannot read '", path, "': Is a directory");
  // Devices and pipes could stream without end (/dev/zero).
  if (!S_ISREG(st.st_mode)) fail(ASM_E_IO, "cannot read '", path, "': not a regular file");
  std::string data(static_cast<std::size_t>(st.st_size), '\0');
  data.resize(std::fread(data.data(), 1, data.size(), raw));
  if (std::ferror(raw)) fail(ASM_E_IO, "cannot read '", path, "': ", std::strerror(errno));
  return data;
}

/// Buffered output file, written to a temporary file beside the target and
/// renamed over it by close(): the target is replaced whole or not at all
/// (a .pvd rewritten after every frame stays complete). Text and bytes are
/// appended to buffer() (flushed in large chunks); every write error is an
/// ASM_E_IO naming the target. If close() is not reached (an exception on
/// the way), the destructor removes the temporary file.
class OutputFile {
 public:
  explicit OutputFile(std::string path) : path_(std::move(path)) {
    static std::atomic<unsigned> counter{0};
    struct stat st {};
    if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
      temp_ = path_;  // a device or pipe: written in place, never replaced
    } else {
      temp_ = path_ + ".asmesh-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) +
              ".tmp";
    }
    file_ = std::fopen(temp_.c_str(), "wb");
    if (!file_) fail(ASM_E_IO, "cannot open '", path_, "' for writing: ", std::strerror(errno));
    buffer_.reserve(kChunk + 4096);
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile() {
    if (file_) {
      std::fclose(file_);
      if (temp_ != path_) std::remove(temp_.c_str());
    }
  }

  std::string& buffer() { return buffer_; }
  const std::string& path() const { return path_; }

  /// Flushes when the buffer is large; call after each record.
  void maybe_flush() {
    if (buffer_.size() >= kChunk) flush();
  }

  void write(const void* data, std::size_t size) {
    if (size == 0) return;
    if (size >= kChunk) {
      flush();
      put(data, size);
    } else {
      buffer_.append(static_cast<const char*>(data), size);
      maybe_flush();
    }
  }

  void close() {
    flush();
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) {
      const int err = errno;
      if (temp_ != path_) std::remove(temp_.c_str());
      fail(ASM_E_IO, "cannot write '", path_, "': ", std::strerror(err));
    }
    if (temp_ != path_ && std::rename(temp_.c_str(), path_.c_str()) != 0) {
      const int err = errno;
      std::remove(temp_.c_str());
      fail(ASM_E_IO, "cannot write '", path_, "': ", std::strerror(err));
    }
  }

 private:
  static constexpr std::size_t kChunk = 1 << 20;

  void flush() {
    put(buffer_.data(), buffer_.size());
    buffer_.clear();
  }
  void put(const void* data, std::size_t size) {
    if (size != 0 && std::fwrite(data, 1, size, file_) != size)
      fail(ASM_E_IO, "cannot write '", path_, "': ", std::strerror(errno));
  }

  std::string path_;
  std::string temp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

// ---------------------------------------------------------------- numbers ---

/// Shortest decimal text that reads back to exactly the same double.
inline void append_double(std::string& out, double value) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

template <class Int>
inline void append_int(std::string& out, Int value) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

/// strtod in the "C" locale, for the rare out-of-range cases.
/// Appends "x y z\n" with exact (shortest round-trip) decimals.
inline void append_xyz_line(std::string& out, const double* p) {
  append_double(out, p[0]);
  out += ' ';
  append_double(out, p[1]);
  out += ' ';
  append_double(out, p[2]);
  out += '\n';
}

inline double strtod_c(const std::string& text) {
  static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", locale_t{});
  return strtod_l(text.c_str(), nullptr, c_locale);
}

/// Parses the whole token as a double (a leading '+' is allowed, as are
/// "inf" and "nan"). A value below the smallest subnormal reads as zero;
/// one beyond the largest double fails.
inline bool parse_double(std::string_view token, double& out) {
  const char* begin = token.data();
  const char* const end = begin + token.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && (*begin == '-' || *begin == '+')) return false;
  }
  if (begin == end) return false;
  const auto r = std::from_chars(begin, end, out);
  if (r.ptr != end) return false;
  if (r.ec == std::errc()) return true;
  if (r.ec != std::errc::result_out_of_range) return false;
  out = strtod_c(std::string(begin, end));
  return std::isfinite(out);
}

/// Parses the whole token as an integer of type Int (leading '+' allowed).
template <class Int>
inline bool parse_int(std::string_view token, Int& out) {
  const char* begin = token.data();
  const char* const end = begin + token.size();
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && *begin == '-') return false;
  }
  if (begin == end) return false;
  const auto r = std::from_chars(begin, end, out);
  return r.ec == std::errc() && r.ptr == end;
}

// --------------------------------------------------------------- scanning ---

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// Iterates over the lines of a buffer ('\n' or "\r\n" endings), counting
/// them from 1.
class LineReader {
 public:
  LineReader(const char* begin, const char* end) : p_(begin), end_(end) {}

  bool next(std::string_view& line) {
    if (p_ >= end_) return false;
    const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
    const char* line_end = nl ? static_cast<const char*>(nl) : end_;
    line = std::string_view(p_, static_cast<std::size_t>(line_end - p_));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    p_ = nl ? line_end + 1 : end_;
    ++line_no_;
    return true;
  }
  std::size_t line_no() const { return line_no_; }
  const char* position() const { return p_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* p_;
  const char* end_;
  std::size_t line_no_ = 0;
};

/// Takes the next whitespace-separated token off the front of line.
inline bool next_token(std::string_view& line, std::string_view& token) {
  std::size_t i = 0;
  const std::size_t n = line.size();
  while (i < n && is_space(line[i])) ++i;
  if (i == n) {
    line = std::string_view();
    token = std::string_view();
    return false;
  }
  std::size_t j = i;
  while (j < n && !is_space(line[j])) ++j;
  token = line.substr(i, j - i);
  line.remove_prefix(j);
  return true;
}

/// Cuts a line at the first '#'.
inline std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

/// Text from a file for an error message: at most 40 characters, with
/// non-printable bytes as \xNN (a hostile file must not put control
/// characters or megabytes into a host's log).
inline std::string printable(std::string_view token) {
  std::string out;
  const std::size_t n = token.size() < 40 ? token.size() : 40;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (n < token.size()) out += "...";
  return out;
}

/// A token for an error message: printable(token) in single quotes.
inline std::string quoted(std::string_view token) { return "'" + printable(token) + "'"; }

/// Throws ASM_E_FORMAT "path:line: message".
template <class... Parts>
[[noreturn]] void fail_at_line(const std::string& path, std::size_t line, Parts&&... parts) {
  fail(ASM_E_FORMAT, path, ":", line, ": ", std::forward<Parts>(parts)...);
}

// ---------------------------------------------------------------- escapes ---

/// Percent-escapes bytes <= 0x20, 0x7f and '%' so that any string becomes a
/// single token of printable characters.
inline std::string percent_encode(std::string_view text) {
  static const char hex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c <= 0x20 || c == 0x7f || c == '%') {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

/// Inverse of percent_encode; false on a malformed escape.
inline bool percent_decode(std::string_view text, std::string& out) {
  out.clear();
  auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    if (i + 2 >= text.size()) return false;
    const int hi = digit(text[i + 1]);
    const int lo = digit(text[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return true;
}

// ------------------------------------------------------------- mesh data ---

/// Consistency of the arrays a writer is given: xyz and tri sizes multiples
/// of 3, indices in range, field sizes. ASM_E_INVALID_ARGUMENT, the message
/// starting with context (e.g. "cannot write 'mesh.ply'") and naming the
/// offending element.
inline void check_mesh_data(const MeshData& mesh, const std::string& context) {
  if (mesh.xyz.size() % 3 != 0)
    fail(ASM_E_INVALID_ARGUMENT, context, ": ", mesh.xyz.size(),
         " coordinates are not a multiple of 3");
  if (mesh.tri.size() % 3 != 0)
    fail(ASM_E_INVALID_ARGUMENT, context, ": ", mesh.tri.size(),
         " triangle indices are not a multiple of 3");
  const std::size_t nv = mesh.vertex_count();
  if (nv > static_cast<std::size_t>(INT32_MAX))
    fail(ASM_E_INVALID_ARGUMENT, context, ": ", nv,
         " vertices are more than int32 indices can address");
  for (std::size_t i = 0; i < mesh.tri.size(); ++i) {
    const std::int32_t v = mesh.tri[i];
    if (v < 0 || static_cast<std::size_t>(v) >= nv)
      fail(ASM_E_INVALID_ARGUMENT, context, ": triangle ", i / 3, " uses vertex ", v,
           ", but there are only ", nv, " vertices");
  }
  for (const FieldData& f : mesh.fields) {
    if (f.components < 1 || f.components > 16)
      fail(ASM_E_INVALID_ARGUMENT, context, ": field '", f.name, "' has ", f.components,
           " components (1..16)");
    if (f.values.size() != nv * static_cast<std::size_t>(f.components))
      fail(ASM_E_INVALID_ARGUMENT, context, ": field '", f.name, "' has ", f.values.size(),
           " values, expected ", nv * static_cast<std::size_t>(f.components));
  }
}

/// "cannot write 'path'", the context of a writer's argument errors.
inline std::string cannot_write(const std::string& path) { return "cannot write '" + path + "'"; }

/// Appends polygon (already resolved 0-based indices) as a triangle fan
/// (v0 v1 v2), (v0 v2 v3), ...
inline void append_fan(std::vector<std::int32_t>& tri, const std::int32_t* poly, std::size_t n) {
  for (std::size_t k = 1; k + 1 < n; ++k) {
    tri.push_back(poly[0]);
    tri.push_back(poly[k]);
    tri.push_back(poly[k + 1]);
  }
}

}  // namespace asmesh::io::detail
