// Internal error type: every failure inside the library is an asmesh::Error
// carrying a public status code (ASM_E_*) and a message naming the offending
// element. The C API layer (src/capi) turns it into a status and the
// thread-local last-error text; nothing else ever crosses the ABI.
#pragma once

#include <charconv>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "asmesh/asmesh.h"

namespace asmesh {

class Error : public std::runtime_error {
 public:
  Error(asm_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  asm_status status() const noexcept { return status_; }

 private:
  asm_status status_;
};

namespace detail {
inline void put(std::ostringstream& os, double x) {
  // Shortest text that reads back as the same double (1e-06, not
  // 9.9999999999999995e-07).
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  os.write(buf, r.ptr - buf);
}
inline void put(std::ostringstream& os, float x) { put(os, static_cast<double>(x)); }
template <class T>
void put(std::ostringstream& os, const T& x) {
  os << x;
}
inline void append(std::ostringstream&) {}
template <class T, class... Rest>
void append(std::ostringstream& os, T&& first, Rest&&... rest) {
  put(os, first);
  append(os, std::forward<Rest>(rest)...);
}
}  // namespace detail

/// Throws Error(status, concatenation of the parts).
template <class... Parts>
[[noreturn]] void fail(asm_status status, Parts&&... parts) {
  std::ostringstream os;
  detail::append(os, std::forward<Parts>(parts)...);
  throw Error(status, os.str());
}

}  // namespace asmesh
