// Where tests find the shared Ouster samples, the source tree and the built binaries.
#pragma once

#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <iostream>
#include <string>

namespace pt_test {

// Defined in paths.cpp, the one test file compiled with the checkout's paths.
std::filesystem::path shared_dir();
std::filesystem::path source_dir();
std::filesystem::path binary_dir();
inline std::filesystem::path samples_dir() { return shared_dir() / "ouster-samples"; }
inline std::string persontrack_bin() { return (binary_dir() / "persontrack").string(); }
inline std::string persontrackd_bin() { return (binary_dir() / "persontrackd").string(); }

// Skips the running test case: prints the marker ctest looks for (SKIP_REGULAR_EXPRESSION in
// CMakeLists.txt), so the summary counts it as skipped, never as passed. The marker stands for
// the whole test case: call it before any check, never inside a SECTION.
#define PT_SKIP(reason)                                          \
    do {                                                         \
        std::cout << "PT_TEST_SKIPPED: " << reason << std::endl; \
        WARN("skipped: " << reason);                             \
        return;                                                  \
    } while (0)

// Real-capture tests need the Ouster samples: "" when they are there, else why not (paths.cpp).
std::string samples_missing();
#define PT_REQUIRE_SAMPLES()                                                                \
    do {                                                                                    \
        if (const std::string pt_missing = pt_test::samples_missing(); !pt_missing.empty()) \
            PT_SKIP(pt_missing);                                                            \
    } while (0)

// A scratch folder per test run, removed by the OS tmp cleaner; unique per process.
inline std::filesystem::path scratch_dir(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() /
               ("persontrack-test-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace pt_test
