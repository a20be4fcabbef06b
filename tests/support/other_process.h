// Another process for tests of what two processes do to one file: a forked child runs `setup`
// (opening a store, beginning a trial), says so, and then stays alive, holding what it set up,
// until the test kills it.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

namespace explora::testing {

class OtherProcess {
 public:
  /// Forks; returns once the child has run `setup`. pid() < 0 when either step failed.
  explicit OtherProcess(const std::function<void()>& setup) {
    int ready[2];
    if (pipe(ready) != 0) return;
    const pid_t child = fork();
    if (child < 0) return;
    if (child == 0) {
      close(ready[0]);
      // nothing may unwind into the test runner's copy in the child
      try {
        setup();
      } catch (...) {
        _exit(3);
      }
      const char byte = 1;
      if (::write(ready[1], &byte, 1) != 1) _exit(2);
      for (;;) pause();
    }
    close(ready[1]);
    char byte = 0;
    const bool began = ::read(ready[0], &byte, 1) == 1;
    close(ready[0]);
    pid_ = child;
    if (!began) kill();
  }
  ~OtherProcess() { kill(); }

  pid_t pid() const { return pid_; }
  /// SIGKILL, as by the OOM killer or a second Ctrl-C, and reaped.
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace explora::testing
