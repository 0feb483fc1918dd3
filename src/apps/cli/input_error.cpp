// The one table of input problems -> exit code and text, and the mapping of lower layers'
// exceptions onto it.
#include "input_error.h"

#include <filesystem>
#include <iostream>

#include "persontrack/daemon/config.h"
#include "persontrack/daemon/offline_replay.h"
#include "persontrack/eval/frames.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/sim/scenario.h"

namespace persontrack::cli {
namespace {

// Texts name the problem and, where there is one, what to do about it.
constexpr ProblemInfo kProblems[] = {
    {Problem::BadArgument, kExitUsage, "bad argument"},
    {Problem::FrameNotFound, kExitUsage, "no such frame"},
    {Problem::MissingInput, kExitNoInput, "no such file"},
    {Problem::MissingMetadata, kExitNoInput,
     "no metadata: give --meta M.json or put X.json beside X.pcap"},
    {Problem::BadCapture, kExitDataErr, "not a readable pcap capture"},
    {Problem::BadMetadata, kExitDataErr, "metadata cannot describe a sensor"},
    {Problem::BadInput, kExitDataErr, "malformed"},
    {Problem::WrongProfile, kExitDataErr, "packets do not fit the metadata's lidar profile"},
    {Problem::ModeMismatch, kExitDataErr, "packets do not fit the metadata's lidar mode"},
    {Problem::NoLidarPackets, kExitDataErr, "no packets to the lidar port"},
    {Problem::NoScan, kExitDataErr, "no complete lidar scan in the capture"},
    {Problem::NoTracks, kExitDataErr,
     "no TRACKS lines: not the output of `persontrack replay` or the daemon"},
    {Problem::CannotCreate, kExitCantCreat, "cannot open for writing"},
    {Problem::WriteFailed, kExitIoErr, "write failed"},
    {Problem::Config, kExitConfig, "bad configuration"},
};

std::string message(Problem p, const std::string& subject, const std::string& detail) {
    const std::string text = detail.empty() ? problem_info(p).text : detail;
    return subject.empty() ? text : subject + ": " + text;
}

}  // namespace

const ProblemInfo& problem_info(Problem p) {
    for (const auto& row : kProblems)
        if (row.problem == p) return row;
    return kProblems[0];
}

CliError::CliError(Problem p, const std::string& subject, const std::string& detail)
    : std::runtime_error(message(p, subject, detail)), problem(p) {}

int report(const char* tool, const CliError& e) {
    std::cerr << "persontrack " << tool << ": " << e.what() << "\n";
    return problem_info(e.problem).exit_code;
}

int report_current(const char* tool, const std::exception_ptr& e, const std::string& subject) {
    // The layers below already name the file (and line or field) in what().
    auto as = [&](Problem p, const std::exception& x) {
        return report(tool, CliError(p, "", x.what()));
    };
    try {
        std::rethrow_exception(e);
    } catch (const CliError& x) {
        return report(tool, x);
    } catch (const io::PcapError& x) {
        return as(Problem::BadCapture, x);
    } catch (const ouster::MetadataError& x) {
        return as(Problem::BadMetadata, x);
    } catch (const sim::ScenarioError& x) {
        return as(Problem::BadInput, x);
    } catch (const eval::NoInputError& x) {
        return as(Problem::MissingInput, x);
    } catch (const eval::InputError& x) {
        return as(Problem::BadInput, x);
    } catch (const daemon::ReplayError& x) {
        return as(x.exit_code == kExitNoInput ? Problem::MissingInput : Problem::BadCapture, x);
    } catch (const daemon::ConfigError& x) {
        return as(Problem::Config, x);
    } catch (const std::exception& x) {
        std::cerr << "persontrack " << tool << ": " << subject << ": internal error: " << x.what()
                  << "\n";
        return kExitSoftware;
    }
}

void require_file(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw CliError(Problem::MissingInput, path);
    if (std::filesystem::is_directory(path, ec))
        throw CliError(Problem::MissingInput, path, "is a directory, not a file");
}

void warn(const char* tool, const std::string& text) {
    std::cerr << "persontrack " << tool << ": warning: " << text << "\n";
}

}  // namespace persontrack::cli
