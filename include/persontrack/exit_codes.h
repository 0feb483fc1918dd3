// Distinct process exit codes (sysexits.h values) so scripts can tell failures apart.
#pragma once

namespace persontrack {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;    // a check failed (e.g. a test assertion in a tool)
constexpr int kExitUsage = 64;     // EX_USAGE: bad command line
constexpr int kExitDataErr = 65;   // EX_DATAERR: input file malformed (pcap, metadata, scenario)
constexpr int kExitNoInput = 66;   // EX_NOINPUT: input file missing or unreadable
constexpr int kExitSoftware = 70;  // EX_SOFTWARE: internal error
constexpr int kExitCantCreat = 73; // EX_CANTCREAT: output file cannot be written
constexpr int kExitIoErr = 74;     // EX_IOERR: socket or I/O failure
constexpr int kExitConfig = 78;    // EX_CONFIG: bad configuration

}  // namespace persontrack
