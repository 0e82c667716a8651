#include "app/interrupt.hpp"

#include <atomic>
#include <csignal>

namespace granula {

static std::atomic<bool> stop{false};

extern "C" void granulaStopHandler(int) {
    stop = true;
}

void installStopHandler() {
    std::signal(SIGINT, granulaStopHandler);
    std::signal(SIGTERM, granulaStopHandler);
}

bool stopRequested() {
    return stop.load();
}

} // namespace granula
