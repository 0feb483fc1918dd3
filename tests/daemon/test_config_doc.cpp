// The shipped config/persontrack.yaml documents every pipeline setting, written from the
// settings table, and every documented default loads as the default.
#include <catch2/catch.hpp>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "../support/paths.h"
#include "persontrack/daemon/config.h"
#include "persontrack/daemon/config_doc.h"
#include "persontrack/perception/settings.h"

using persontrack::daemon::parse_config;
namespace pp = persontrack::perception;

namespace {

std::string shipped_config() {
    std::ifstream in((pt_test::source_dir() / "config" / "persontrack.yaml").string());
    REQUIRE(in);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The last component of every setting's key: only those lines are "# key: value" ones.
std::set<std::string> leaf_names() {
    std::set<std::string> names;
    for (const auto& s : pp::pipeline_settings()) {
        const std::string key = s.key;
        names.insert(key.substr(key.rfind('.') + 1));
    }
    return names;
}

}  // namespace

TEST_CASE("config/persontrack.yaml's pipeline reference is the settings table's", "[config]") {
    // A setting added, renamed or re-documented in src/perception/settings.cpp without running
    // tools/gen-config-pipeline fails here.
    const std::string text = shipped_config();
    const std::string block = persontrack::daemon::pipeline_settings_yaml();
    CHECK(text.find("\npipeline:\n") != std::string::npos);
    CHECK(text.find(block) != std::string::npos);
}

TEST_CASE("every commented pipeline default in config/persontrack.yaml loads and is the default",
          "[config]") {
    // Uncommenting every "# key: value" line of the pipeline section must give a valid config
    // (names, types and ranges right) equal to the default preset on every setting.
    std::istringstream in(shipped_config());
    std::stringstream out;
    const std::regex commented(R"(^(\s+)# ([a-z_]+): (.+)$)");
    const std::set<std::string> leaves = leaf_names();
    bool in_pipeline = false;
    size_t uncommented = 0;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line[0] != ' ' && line[0] != '#') in_pipeline = line == "pipeline:";
        std::smatch m;
        if (in_pipeline && std::regex_match(line, m, commented) && m[2] != "frame_period_s" &&
            leaves.count(m[2])) {
            line = std::string(m[1]) + std::string(m[2]) + ": " + std::string(m[3]);
            ++uncommented;
        }
        out << line << '\n';
    }
    CHECK(uncommented == pp::pipeline_settings().size() - 1);  // all but frame_period_s
    const auto c = parse_config(out.str(), "persontrack.yaml (uncommented)");
    const auto d = parse_config("", "x");
    CHECK(pp::differing_settings(c.pipeline, d.pipeline).empty());
}
