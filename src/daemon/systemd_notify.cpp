// Thin wrappers over libsystemd's sd_notify.
#include "persontrack/daemon/systemd_notify.h"

#include <systemd/sd-daemon.h>

namespace persontrack::daemon {

void notify_ready() { sd_notify(0, "READY=1"); }
void notify_reloading() { sd_notify(0, "RELOADING=1"); }
void notify_stopping() { sd_notify(0, "STOPPING=1"); }
void notify_status(const std::string& text) { sd_notify(0, ("STATUS=" + text).c_str()); }
void notify_watchdog() { sd_notify(0, "WATCHDOG=1"); }

uint64_t watchdog_interval_us() {
    uint64_t usec = 0;
    return sd_watchdog_enabled(0, &usec) > 0 ? usec / 2 : 0;
}

}  // namespace persontrack::daemon
