#include "cramq/core/signal_cleanup.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace cramq {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
constexpr const char* kCompanions[] = {"-journal", "-wal", "-shm"};
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

enum SlotState : int { kFree = 0, kFilling = 1, kActive = 2 };

struct Slot {
  std::atomic<int> state{kFree};
  bool companions = false;
  char path[kMaxPath + 16] = {};
};

Slot g_slots[kSlots];

// Only async-signal-safe calls: unlink, signal, raise; no allocation, no locks.
void remove_registered(int sig) {
  for (Slot& slot : g_slots) {
    if (slot.state.load(std::memory_order_acquire) != kActive) continue;
    ::unlink(slot.path);
    if (!slot.companions) continue;
    char with_suffix[kMaxPath + 16];
    const std::size_t n = std::strlen(slot.path);
    for (const char* suffix : kCompanions) {
      std::memcpy(with_suffix, slot.path, n);
      std::memcpy(with_suffix + n, suffix, std::strlen(suffix) + 1);
      ::unlink(with_suffix);
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_handlers() {
  for (int sig : kSignals) {
    struct sigaction current {};
    if (::sigaction(sig, nullptr, &current) != 0) continue;
    if ((current.sa_flags & SA_SIGINFO) != 0 || current.sa_handler != SIG_DFL) continue;
    struct sigaction ours {};
    ours.sa_handler = remove_registered;
    ::sigemptyset(&ours.sa_mask);
    for (int other : kSignals) ::sigaddset(&ours.sa_mask, other);  // one cleanup at a time
    ::sigaction(sig, &ours, nullptr);
  }
}

}  // namespace

SignalCleanup::SignalCleanup(const std::string& path, bool sqlite_companions) {
  static std::once_flag installed;
  std::call_once(installed, install_handlers);
  if (path.empty() || path.size() > kMaxPath || path.find('\0') != std::string::npos) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].companions = sqlite_companions;
    g_slots[i].state.store(kActive, std::memory_order_release);
    slot_ = i;
    return;
  }
}

SignalCleanup::~SignalCleanup() {
  if (slot_ >= 0) g_slots[slot_].state.store(kFree, std::memory_order_release);
}

}  // namespace cramq
