// The pipeline settings table rendered for people: the YAML reference and --settings.
#include "persontrack/daemon/config_doc.h"

#include <sstream>
#include <vector>

#include "persontrack/perception/params.h"
#include "persontrack/perception/settings.h"

namespace persontrack::daemon {

namespace {

using perception::Setting;

constexpr size_t kWidth = 96;  // the repository's line length

// Words of `text` in lines of at most kWidth characters, each starting with `prefix`.
std::vector<std::string> wrapped(const std::string& text, const std::string& prefix) {
    std::vector<std::string> lines;
    std::istringstream words(text);
    std::string word, line;
    while (words >> word) {
        if (!line.empty() && prefix.size() + line.size() + 1 + word.size() > kWidth) {
            lines.push_back(prefix + line);
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
    }
    if (!line.empty()) lines.push_back(prefix + line);
    return lines;
}

// "(m; 0 <= x <= 1000; paper: 0.5)": what the meaning leaves out.
std::string details(const Setting& s, const perception::PipelineParams& paper,
                    const perception::PipelineParams& def) {
    std::string d = s.unit;
    const std::string range = perception::setting_range(s);
    if (range != "true or false") d += (d.empty() ? "" : "; ") + range;
    const std::string pv = perception::setting_value(s, paper);
    if (pv != perception::setting_value(s, def)) d += (d.empty() ? "" : "; ") + ("paper: " + pv);
    return d.empty() ? "" : " (" + d + ")";
}

std::string section_of(const std::string& key) {
    const size_t dot = key.find('.');
    return dot == std::string::npos ? "" : key.substr(0, dot);
}

}  // namespace

std::string pipeline_settings_yaml() {
    const auto def = perception::preset_params("default");
    const auto paper = perception::preset_params("paper");
    std::ostringstream out;
    out << "  # Every value below is the \"default\" preset's; they are commented out so that the\n"
           "  # preset chooses them. Uncomment a line to override that one value. (Written by\n"
           "  # tools/gen-config-pipeline from the settings table, src/perception/settings.cpp.)\n";
    std::string section;
    for (const Setting& s : perception::pipeline_settings()) {
        const std::string key = s.key;
        if (key == "frame_period_s") continue;  // documented by hand: the sensor sets it
        const std::string sec = section_of(key);
        if (sec != section && !sec.empty()) out << "  " << sec << ":\n";
        section = sec;
        const std::string indent = sec.empty() ? "  " : "    ";
        for (const auto& l : wrapped(s.meaning + details(s, paper, def), indent + "# "))
            out << l << '\n';
        out << indent << "# " << key.substr(sec.empty() ? 0 : sec.size() + 1) << ": "
            << perception::setting_value(s, def) << '\n';
    }
    return out.str();
}

std::string pipeline_settings_help() {
    const auto def = perception::preset_params("default");
    const auto paper = perception::preset_params("paper");
    std::ostringstream out;
    out << "Pipeline settings (YAML `pipeline:` section, or --set pipeline.KEY=VALUE); the value\n"
           "shown is the default preset's, the paper preset's when it differs.\n\n";
    for (const Setting& s : perception::pipeline_settings()) {
        out << "pipeline." << s.key << " = " << perception::setting_value(s, def) << '\n';
        for (const auto& l : wrapped(s.meaning + details(s, paper, def), "    ")) out << l << '\n';
    }
    return out.str();
}

}  // namespace persontrack::daemon
