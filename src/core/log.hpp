// Process-wide diagnostic sink: the library never prints; messages go to the
// host's log callback (asm_set_log_callback) if one is installed.
#pragma once

#include <cstdint>
#include <string>

#include "asmesh/asmesh.h"

namespace asmesh {

void set_log_sink(asm_log_fn fn, std::int32_t max_level, void* user_data);
/// True if a message at `level` would reach a callback (cheap check).
bool log_enabled(std::int32_t level);
void log_message(std::int32_t level, const std::string& message);

}  // namespace asmesh
