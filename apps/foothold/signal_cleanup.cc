#include "signal_cleanup.h"

#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "foothold/base/file_util.h"

namespace foothold::cli {

void RemoveStagedFoldersOnSignal() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // inherited by every thread started later
    std::thread([signals] {
      int signal = 0;
      if (sigwait(&signals, &signal) != 0) return;
      RemoveStagedFolders();
      std::fprintf(stderr, "foothold: stopped by signal %d; nothing written\n", signal);
      std::_Exit(128 + signal);
    }).detach();
  });
}

}  // namespace foothold::cli
