// Every way a persontrack tool's input or output can be wrong, each with one exit code and one
// text, for all subcommands alike (docs/cli.md lists them).
#pragma once

#include <exception>
#include <stdexcept>
#include <string>

namespace persontrack::cli {

enum class Problem {
    BadArgument,      // 64: an option's value makes no sense
    FrameNotFound,    // 64: --frame names a frame the input does not hold
    MissingInput,     // 66: a file given on the command line is not there
    MissingMetadata,  // 66: no --meta and no X.json beside X.pcap, or --meta is not there
    BadCapture,       // 65: not a pcap file
    BadMetadata,      // 65: metadata that cannot describe a sensor
    BadInput,         // 65: a malformed scenario, truth or tracks file
    WrongProfile,     // 65: packets of another size than the metadata's profile
    ModeMismatch,     // 65: packets of the metadata's size but another lidar mode (width)
    NoLidarPackets,   // 65: nothing to the lidar port
    NoScan,           // 65: lidar packets, but no scan came out
    NoTracks,         // 65: a tracks file without TRACKS lines
    CannotCreate,     // 73: an output file cannot be opened
    WriteFailed,      // 74: writing an output file (or a socket) failed
    Config,           // 78: a daemon config or --set key that cannot be used
};

// One row of the table: the exit code and what the tool says after "persontrack TOOL: SUBJECT: ".
struct ProblemInfo {
    Problem problem;
    int exit_code;
    const char* text;  // the fixed text, or the lead-in before a detail from the layer below
};
const ProblemInfo& problem_info(Problem p);

// Thrown by the tools' shared steps; what() is "SUBJECT: TEXT[: DETAIL]".
struct CliError : std::runtime_error {
    CliError(Problem p, const std::string& subject, const std::string& detail = "");
    Problem problem;
};

// Prints "persontrack TOOL: WHAT" on stderr and returns the problem's exit code.
int report(const char* tool, const CliError& e);
// The same for the exceptions of the layers below (pcap, metadata, scenario, eval, config) and
// CliError; anything else is an internal error (70) naming the subject.
int report_current(const char* tool, const std::exception_ptr& e, const std::string& subject);

// Throws CliError(MissingInput) when `path` is not there or is a directory.
void require_file(const std::string& path);

// A warning line on stderr: "persontrack TOOL: warning: TEXT".
void warn(const char* tool, const std::string& text);

}  // namespace persontrack::cli
