// Where tests find the shared Ouster samples, the source tree and the built binaries.
#pragma once

#include <filesystem>
#include <string>
#include <unistd.h>

#include <catch2/catch.hpp>

namespace pt_test {

// Defined in paths.cpp, the one test file compiled with the checkout's paths.
std::filesystem::path shared_dir();
std::filesystem::path source_dir();
std::filesystem::path binary_dir();
inline std::filesystem::path samples_dir() { return shared_dir() / "ouster-samples"; }
inline std::string persontrack_bin() { return (binary_dir() / "persontrack").string(); }
inline std::string persontrackd_bin() { return (binary_dir() / "persontrackd").string(); }

// Real-capture tests need ../shared/ouster-samples beside the checkout; say so plainly if absent.
#define PT_REQUIRE_SAMPLES()                                                                   \
    do {                                                                                       \
        if (!std::filesystem::exists(pt_test::samples_dir())) {                                \
            WARN("SKIPPED: " << pt_test::samples_dir().string()                                \
                             << " is absent; the real-capture checks need ../shared beside "  \
                                "the checkout");                                               \
            return;                                                                            \
        }                                                                                      \
    } while (0)

// A scratch folder per test run, removed by the OS tmp cleaner; unique per process.
inline std::filesystem::path scratch_dir(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() /
               ("persontrack-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace pt_test
