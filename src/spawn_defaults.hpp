// Child processes (ffmpeg, python) start with the default actions for the signals bfsim ignores
// or catches (SIGPIPE, SIGINT, SIGTERM), so a child stops as any program would.
#pragma once

#include <csignal>
#include <spawn.h>

namespace bfsim {

// Initialises `attr` (the caller destroys it) to reset those signals in the child.
inline void init_default_signals(posix_spawnattr_t& attr) {
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGPIPE);
  sigaddset(&def, SIGINT);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
}

}  // namespace bfsim
