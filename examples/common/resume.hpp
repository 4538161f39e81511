// What the mixer examples share when they resume a run from a checkpoint: the options saved
// with the run must equal the flags given now, and the CSV the run writes continues where the
// checkpoint was taken (rows a run wrote after it are dropped).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <wetdem/core/error.hpp>

namespace wetdem::examples {

/// Each given option must equal the one saved in `checkpoint`; the error names the flag, its
/// value now and the saved one.
inline void check_saved_options(const std::vector<std::string>& flags, const std::vector<double>& given,
                                const std::vector<double>& saved, const std::string& checkpoint) {
    for (std::size_t k = 0; k < given.size(); ++k) {
        const bool have = k < saved.size() && saved.size() == given.size();
        if (!have || saved[k] != given[k])
            throw invalid_parameter(flags.at(k), given[k],
                                    (have ? "{" + std::to_string(saved[k]) + "}" : std::string("the saved value")) +
                                        ": the value of the run in " + checkpoint);
    }
}

/// Cuts the CSV back to the `bytes` it held at the checkpoint and opens it for appending.
inline void reopen_csv_at(std::ofstream& csv, const std::filesystem::path& path, std::uint64_t bytes) {
    if (!std::filesystem::exists(path) || std::filesystem::file_size(path) < bytes)
        throw file_error(path.string(), "missing or shorter than the " + std::to_string(bytes) +
                                            " bytes it held at the checkpoint: resume with the same --out");
    std::filesystem::resize_file(path, bytes);
    csv.open(path, std::ios::app);
    if (!csv) throw file_error(path.string(), "cannot open for appending");
}

}  // namespace wetdem::examples
