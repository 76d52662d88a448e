// app/interrupt.h: SIGINT / SIGTERM as a request to stop after the frame in flight.
//
//   app::install_interrupt_handlers();
//   for (...) { if (app::pending_interrupt()) break; render_and_write_one_frame(); }
//   return 128 + app::pending_interrupt();   // 130 for SIGINT, 143 for SIGTERM
//
// The handlers only record the signal (async-signal-safe); frame writes in progress complete,
// so no partial file ever sits under a final name. They are one-shot per signal: a second signal
// of the same kind (SIGINT after SIGINT) takes the default action and terminates at once (a
// hidden temporary may then be left behind, never a final file); a SIGTERM after a SIGINT is
// only recorded.
#pragma once

namespace app {

void install_interrupt_handlers();
// The first SIGINT or SIGTERM received since install_interrupt_handlers(), or 0.
int pending_interrupt();

}  // namespace app
