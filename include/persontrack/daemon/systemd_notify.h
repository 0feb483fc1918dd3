// sd_notify(3) messages; each is a no-op when not started by systemd (NOTIFY_SOCKET unset).
#pragma once

#include <cstdint>
#include <string>

namespace persontrack::daemon {

void notify_ready();
void notify_reloading();  // then notify_ready() when done
void notify_stopping();
void notify_status(const std::string& text);
void notify_watchdog();
// Microseconds between WATCHDOG=1 pings systemd expects (half WatchdogSec), 0 when disabled.
uint64_t watchdog_interval_us();

}  // namespace persontrack::daemon
