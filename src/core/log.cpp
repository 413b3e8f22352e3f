#include "core/log.hpp"

#include <atomic>
#include <mutex>

namespace asmesh {

namespace {
std::mutex g_mutex;
asm_log_fn g_fn = nullptr;
void* g_user = nullptr;
std::atomic<std::int32_t> g_level{-1};
thread_local bool t_in_callback = false;  // no re-entry from inside the callback
}  // namespace

void set_log_sink(asm_log_fn fn, std::int32_t max_level, void* user_data) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_fn = fn;
  g_user = user_data;
  g_level.store(fn ? max_level : -1);
}

bool log_enabled(std::int32_t level) { return level <= g_level.load(std::memory_order_relaxed); }

void log_message(std::int32_t level, const std::string& message) {
  if (!log_enabled(level) || t_in_callback) return;
  asm_log_fn fn;
  void* user;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    fn = g_fn;
    user = g_user;
  }
  // The callback runs outside the lock so that it may log or reconfigure.
  if (fn) {
    t_in_callback = true;
    fn(level, message.c_str(), user);
    t_in_callback = false;
  }
}

}  // namespace asmesh
