// The shipped systemd units (the daemon's and persontrack-fuse.service) pass `systemd-analyze
// verify` (with ExecStart pointing at the build).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "support/paths.h"

TEST_CASE("systemd units verify clean", "[systemd]") {
    // Proves the units parse with no warnings: a typo in a directive would be reported here.
    if (std::system("command -v systemd-analyze >/dev/null 2>&1") != 0) {
        PT_SKIP("systemd-analyze is not installed");
    }
    const auto dir = pt_test::scratch_dir("units");
    for (const auto* name :
         {"persontrackd.service", "persontrackd@.service", "persontrack-fuse.service"}) {
        std::ifstream in(pt_test::source_dir() / "systemd" / name);
        REQUIRE(in);
        std::stringstream text;
        text << in.rdbuf();
        std::string unit = text.str();
        const bool fuse = std::string(name) == "persontrack-fuse.service";
        const std::string from =
            fuse ? "/usr/local/bin/persontrack " : "/usr/local/bin/persontrackd";
        const std::string to =
            fuse ? pt_test::persontrack_bin() + " " : pt_test::persontrackd_bin();
        for (size_t at = unit.find(from); at != std::string::npos; at = unit.find(from))
            unit.replace(at, from.size(), to);
        const std::string out =
            std::string(name) == "persontrackd@.service" ? "persontrackd@lobby.service" : name;
        std::ofstream(dir / out) << unit;
    }
    const std::string log = (dir / "verify.log").string();
    const std::string cmd = "cd '" + dir.string() +
                            "' && systemd-analyze verify ./persontrackd.service "
                            "./persontrackd@lobby.service ./persontrack-fuse.service >'" +
                            log + "' 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    INFO(text.str());
    CHECK(rc == 0);
    CHECK(text.str().empty());
}
