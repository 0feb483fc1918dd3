// The shipped units' `systemd-analyze security` exposure stays at most 1.0 (docs/reliability.md).
#include <catch2/catch.hpp>
#include <cstdio>
#include <regex>
#include <string>

#include "support/paths.h"

TEST_CASE("systemd units: systemd-analyze security exposure below 2.0", "[systemd][security]") {
    // Proves the hardening is in effect as systemd scores it: dropping an option (e.g.
    // PrivateUsers=, IPAddressDeny=) or widening the sockets raises the score past the bound.
    if (std::system("command -v systemd-analyze >/dev/null 2>&1") != 0) {
        PT_SKIP("systemd-analyze is not installed");
    }
    for (const auto* name : {"persontrackd.service", "persontrackd@.service"}) {
        INFO(name);
        const std::string cmd = "systemd-analyze security --offline=yes '" +
                                (pt_test::source_dir() / "systemd" / name).string() + "' 2>&1";
        std::FILE* p = ::popen(cmd.c_str(), "r");
        REQUIRE(p);
        std::string out;
        char buf[4096];
        for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
        ::pclose(p);
        std::smatch m;
        REQUIRE(
            std::regex_search(out, m, std::regex(R"(Overall exposure level for \S+: ([0-9.]+))")));
        const double score = std::stod(m[1].str());
        INFO(out);
        CHECK(score < 2.0);
        CHECK(score <= 1.0);  // what docs/reliability.md reports; a regression shows here first
    }
}
