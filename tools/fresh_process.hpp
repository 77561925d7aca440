// Benchmarks: a measurement in a fresh process (a cold heap, as a user's `bfsim run` has), its
// result handed back through a pipe.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <type_traits>

namespace bench {

// Runs `measure()` (returning a trivially copyable T) in a forked child; false if the child
// failed to hand a result back.
template <class T, class F>
bool in_fresh_process(F&& measure, T& out) {
  static_assert(std::is_trivially_copyable_v<T>);
  int fds[2];
  if (pipe(fds) != 0) return false;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return false;
  }
  if (pid == 0) {
    close(fds[0]);
    const T r = measure();
    (void)!write(fds[1], &r, sizeof r);
    _exit(0);
  }
  close(fds[1]);
  const bool ok = read(fds[0], &out, sizeof out) == static_cast<ssize_t>(sizeof out);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return ok;
}

}  // namespace bench
