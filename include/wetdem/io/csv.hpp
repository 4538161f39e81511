// CSV time series: a header of column names, then one row per call.
#pragma once

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "../core/error.hpp"

namespace wetdem::io {

class csv_series {
public:
    csv_series(const std::filesystem::path& path, std::vector<std::string> columns)
        : path_(path), columns_(std::move(columns)), os_(path) {
        if (!os_) throw file_error(path.string(), "cannot open for writing");
        os_.precision(12);
        for (std::size_t i = 0; i < columns_.size(); ++i) os_ << (i ? "," : "") << columns_[i];
        os_ << "\n";
    }
    void row(const std::vector<double>& values) {
        if (values.size() != columns_.size())
            throw state_error("csv row of " + std::to_string(values.size()) + " values for " +
                              std::to_string(columns_.size()) + " columns in " + path_.string());
        for (std::size_t i = 0; i < values.size(); ++i) os_ << (i ? "," : "") << values[i];
        os_ << "\n";
        os_.flush();
    }
    const std::filesystem::path& path() const noexcept { return path_; }

private:
    std::filesystem::path path_;
    std::vector<std::string> columns_;
    std::ofstream os_;
};

}  // namespace wetdem::io
