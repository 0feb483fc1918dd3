// Sign checks for counts, durations and distances on the command line.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace persontrack::cli {

// CLI11 2.1's NonNegativeNumber is a Range up to DBL_MAX and prints that bound in full
// ("not in range 0.000000 to 179769313486...") when a user types -1; this says the rule.
inline CLI::Validator sign_check(bool zero_allowed) {
    return CLI::Validator(
        [zero_allowed](std::string& in) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(in, v)) return "Value " + in + " is not a number";
            if (v > 0 || (zero_allowed && v == 0)) return {};
            return "Value " + in + (zero_allowed ? " must be 0 or more" : " must be more than 0");
        },
        zero_allowed ? "NONNEGATIVE" : "POSITIVE");
}

inline const CLI::Validator kNonNegative = sign_check(true);
inline const CLI::Validator kPositive = sign_check(false);

}  // namespace persontrack::cli
