// The examples' thread options and report: --balance and the threads' shares (thread_balance).
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include <wetdem/core/parallel.hpp>

#include "cli.hpp"

namespace wetdem::examples {

/// `--balance fixed|measured` (default fixed); anything else is an error naming the value.
inline thread_balance balance_option(const cli& args) {
    const std::string b = args.text("balance", "fixed");
    if (b != "fixed" && b != "measured") args.fail("--balance must be fixed or measured, got '" + b + "'");
    return b == "measured" ? thread_balance::measured : thread_balance::fixed;
}

/// The JSON name of a balance: "fixed" or "measured".
inline std::string balance_name(thread_balance b) { return b == thread_balance::measured ? "measured" : "fixed"; }

/// The threads' shares of the contact passes' work (scene::thread_shares()) as a JSON array.
inline std::string thread_shares(const std::vector<double>& shares) {
    std::ostringstream o;
    o << "[";
    for (std::size_t t = 0; t < shares.size(); ++t) o << (t ? ", " : "") << shares[t];
    o << "]";
    return o.str();
}

}  // namespace wetdem::examples
