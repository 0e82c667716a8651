#pragma once
// SIGINT/SIGTERM (Ctrl-C, a batch scheduler's pre-emption) ask a run to stop at the end of its
// current step, write a checkpoint and exit, so `granula run --restart DIR` can continue it.
namespace granula {

void installStopHandler();
bool stopRequested();

} // namespace granula
