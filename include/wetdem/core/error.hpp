// Errors: every rejected input names the parameter, its value and the accepted range.
#pragma once

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace wetdem {

/// A parameter given at the API is outside its accepted range.
class invalid_parameter : public std::invalid_argument {
public:
    invalid_parameter(std::string_view name, double value, std::string_view accepted)
        : std::invalid_argument(format(name, value, accepted)), name_(name), value_(value) {}
    const std::string& parameter() const noexcept { return name_; }
    double value() const noexcept { return value_; }

private:
    static std::string format(std::string_view name, double value, std::string_view accepted) {
        std::ostringstream s;
        s.precision(10);
        s << "wetdem: parameter '" << name << "' = " << value << " is outside the accepted range "
          << accepted;
        return s.str();
    }
    std::string name_;
    double value_;
};

/// The scene is not in a state it can be stepped from (bad set-up, NaN during a run...).
class state_error : public std::runtime_error {
public:
    explicit state_error(const std::string& what) : std::runtime_error("wetdem: " + what) {}
};

/// A file could not be read (malformed data file, mesh...).
class file_error : public std::runtime_error {
public:
    file_error(std::string_view file, std::string_view what)
        : std::runtime_error("wetdem: " + std::string(file) + ": " + std::string(what)) {}
};

namespace check {

inline double finite(std::string_view name, double v) {
    if (!std::isfinite(v)) throw invalid_parameter(name, v, "(finite values)");
    return v;
}
inline double positive(std::string_view name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw invalid_parameter(name, v, "(0, inf)");
    return v;
}
inline double non_negative(std::string_view name, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) throw invalid_parameter(name, v, "[0, inf)");
    return v;
}
/// lo < v < hi
inline double open_interval(std::string_view name, double v, double lo, double hi,
                            std::string_view text) {
    if (!(v > lo && v < hi)) throw invalid_parameter(name, v, text);
    return v;
}
/// lo < v <= hi
inline double half_open(std::string_view name, double v, double lo, double hi,
                        std::string_view text) {
    if (!(v > lo && v <= hi)) throw invalid_parameter(name, v, text);
    return v;
}

}  // namespace check
}  // namespace wetdem
