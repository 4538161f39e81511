// Reader for LAMMPS `atom_style sphere` data files ("id type diameter density x y z" atoms), the
// format ../shared/peers/gen_packing.py writes and LAMMPS' write_data produces; box bounds from
// the header, optional Velocities section ("id vx vy vz wx wy wz").
#pragma once

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "../core/error.hpp"

namespace wetdem::io {

struct lammps_atom {
    long id;
    int type;
    double diameter, density;
    std::array<double, 3> x;
    std::array<double, 3> v{0, 0, 0}, omega{0, 0, 0};
};

struct lammps_data {
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    std::vector<lammps_atom> atoms;
};

inline lammps_data read_lammps_data(const std::string& file) {
    std::ifstream is(file);
    if (!is) throw file_error(file, "cannot open");
    lammps_data d;
    std::string line;
    long natoms = -1;
    int lineno = 0;
    auto strip = [](std::string s) {
        if (auto p = s.find('#'); p != std::string::npos) s.erase(p);
        return s;
    };
    std::string section;
    std::unordered_map<long, std::size_t> by_id;
    while (std::getline(is, line)) {
        ++lineno;
        const std::string body = strip(line);
        std::istringstream ls(body);
        std::string first;
        if (!(ls >> first)) continue;
        if (lineno == 1) continue;  // title line
        if (first == "Atoms" || first == "Velocities") {
            section = first;
            continue;
        }
        if (std::isalpha(static_cast<unsigned char>(first[0]))) {
            section = "other";
            continue;
        }
        if (section.empty()) {
            std::istringstream hs(body);
            double a = 0, b = 0;
            std::string k1, k2;
            if (body.find("atoms") != std::string::npos && body.find("types") == std::string::npos) {
                hs >> natoms;
            } else if (hs >> a >> b >> k1 >> k2) {
                const int axis = k1 == "xlo" ? 0 : k1 == "ylo" ? 1 : k1 == "zlo" ? 2 : -1;
                if (axis >= 0) {
                    d.lo[std::size_t(axis)] = a;
                    d.hi[std::size_t(axis)] = b;
                }
            }
            continue;
        }
        std::istringstream as(body);
        if (section == "Atoms") {
            lammps_atom a{};
            if (!(as >> a.id >> a.type >> a.diameter >> a.density >> a.x[0] >> a.x[1] >> a.x[2]))
                throw file_error(file, "line " + std::to_string(lineno) +
                                           ": expected 'id type diameter density x y z'");
            for (double v : {a.diameter, a.density, a.x[0], a.x[1], a.x[2]})
                if (!std::isfinite(v)) throw file_error(file, "line " + std::to_string(lineno) + ": non-finite value");
            by_id[a.id] = d.atoms.size();
            d.atoms.push_back(a);
        } else if (section == "Velocities") {
            long id;
            std::array<double, 6> v{};
            if (!(as >> id >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]))
                throw file_error(file, "line " + std::to_string(lineno) + ": expected 'id vx vy vz wx wy wz'");
            auto it = by_id.find(id);
            if (it == by_id.end()) throw file_error(file, "line " + std::to_string(lineno) + ": unknown atom id");
            auto& a = d.atoms[it->second];
            a.v = {v[0], v[1], v[2]};
            a.omega = {v[3], v[4], v[5]};
        }
    }
    if (natoms >= 0 && long(d.atoms.size()) != natoms)
        throw file_error(file, "header says " + std::to_string(natoms) + " atoms, Atoms section has " +
                                   std::to_string(d.atoms.size()));
    return d;
}

}  // namespace wetdem::io
