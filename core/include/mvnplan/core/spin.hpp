// A busy wait's pause, for threads that wait a few microseconds for one another.
#pragma once

#include <thread>

namespace mvnplan {

/// One turn of a busy wait: the processor's spin-wait hint, and every 64th turn the core
/// yielded to any other thread that wants it (a system call, so not at every turn).
inline void spin_pause(unsigned& turns) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
  if ((++turns & 63U) == 0) std::this_thread::yield();
}

}  // namespace mvnplan
