// The examples' report of where a run's time went (scene::phase_seconds()).
#pragma once

#include <algorithm>
#include <sstream>
#include <string>

namespace wetdem::examples {

/// The parts of the step as fractions of `of` seconds (the loop's wall time, or the phases'
/// total), as a JSON object: integrate, neighbours, contacts, meshes, bridges, transfer.
template <class Phases>
std::string time_shares(const Phases& p, double of) {
    const double t = std::max(1e-300, of);
    std::ostringstream o;
    o << "{\"integrate\": " << p.integrate / t << ", \"neighbours\": " << p.neighbours / t
      << ", \"contacts\": " << p.contacts / t << ", \"meshes\": " << p.meshes / t << ", \"bridges\": " << p.bridges / t
      << ", \"transfer\": " << p.transfer / t << "}";
    return o.str();
}

}  // namespace wetdem::examples
