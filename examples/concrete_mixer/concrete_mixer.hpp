// The concrete mixer's scene (examples/concrete_mixer): its materials, pan and star meshes,
// liquids, transfer and suspension settings, dry premix and water injectors, in one function that
// the example and bench/bench_mixers.cpp both call. Read main.cpp first.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <wetdem/wetdem.hpp>

namespace wetdem::examples::concrete {
namespace u = wetdem::units;
using scene_type = scene<contact::hertz_mindlin<contact::rolling::epsd>, transfer::paper_model<2>,
                         wet_contact::bridges_and_suspension>;

/// The example's options (its flags), SI.
struct options {
    double scale = 0.5;             ///< mixer size against the meshes
    double gravel_radius = 6e-3, cement_radius = 4e-3;
    double fill = 0.04;             ///< height of the dry premix bed
    double rpm = 30;                ///< mixing star speed
    double water = 1.15;            ///< water added / the mix's capacity
    double t_settle = 0.25, t_dry = 1.5, t_water = 0.5;
    double permeability = 1e-8;     ///< of the cement particles (time-scaled, see build())
    double exchange = 20;           ///< x of eq. (2), per second
    double suspension_saturation = 0.95;
    double bond_scale = 10;         ///< surface tension factor
    double droplet_radius = 0;      ///< 0: the gravel radius
    double skin = 0;                ///< 0: the cement radius
    std::filesystem::path meshes;   ///< folder of pan_mixer_pan.stl and pan_mixer_blades.stl
};

/// The scene and what the example needs of it.
struct mixer {
    scene_type s;
    material_id gravel{}, cement{}, paste{}, water{}, steel{};
    wall_id pan{}, star{};
    std::size_t gravel_count = 0, cement_count = 0;
    double capacity = 0;  ///< total liquid the premix can take up (m^3)
};

inline geometry::triangle_mesh scaled(const geometry::triangle_mesh& m, double s, const std::string& name) {
    std::vector<Eigen::Vector3d> v;
    for (const auto& p : m.vertices()) v.emplace_back(s * p[0], s * p[1], s * p[2]);
    return geometry::triangle_mesh::from_indexed(v, m.triangles(), name);
}

/// Builds the whole set-up (time step and skin included) into m; the star stands still until
/// start_star().
inline void build(mixer& m, const options& o) {
    auto& s = m.s;
    const double scale = o.scale, rg = o.gravel_radius, rc = o.cement_radius, fill = o.fill;
    const double t_settle = o.t_settle, t_dry = o.t_dry, t_water = o.t_water;
    const std::filesystem::path& meshes = o.meshes;
    // 1 materials. The cement particle turns into "paste" (same density, low friction) once it
    // is a suspension particle: the liquid then carries the shear (Bingham, eq. 4).
    m.gravel = s.add_material({2650.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "gravel"});
    m.cement = s.add_material({3150.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "cement"});
    m.paste = s.add_material({3150.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "cement paste"});
    m.water = s.add_material({998.0 * u::kilograms_per_cubic_metre, 1e6 * u::pascals, 0.45, "water"});
    m.steel = s.add_material({7800.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.3, "steel"});
    const auto gravel = m.gravel, cement = m.cement, paste = m.paste, water = m.water, steel = m.steel;
    s.set_default_interaction({.restitution = 0.3, .friction = 0.6, .rolling_friction = 0.1});
    for (auto k : {gravel, cement, paste, water, steel})
        s.set_interaction(paste, k, {.restitution = 0.1, .friction = 0.05, .rolling_friction = 0.0});
    s.set_gravity(u::xyz(0.0, 0.0, -9.81) * u::metres_per_second_squared);

    // 2 the mixer: a fixed pan, the mixing star turning about z
    m.pan = s.add_wall(scaled(geometry::read_stl((meshes / "pan_mixer_pan.stl").string()), scale, "pan"), steel, {}, "pan");
    // the star, lowered and widened so that its paddles scrape the bottom and the pan wall at a
    // clearance of 0.3 cement radii: no grain fits between a paddle and the pan (a grain jammed
    // there by a kinematic tool is crushed and shot out of the mixer)
    auto star_mesh = scaled(geometry::read_stl((meshes / "pan_mixer_blades.stl").string()), scale, "mixing star");
    {
        const double R = 0.375 * scale;
        double zmin = 1e9, rmax = 0;
        for (const auto& v : star_mesh.vertices()) {
            zmin = std::min(zmin, double(v[2]));
            rmax = std::max(rmax, std::hypot(double(v[0]), double(v[1])));
        }
        const double wide = (R - 0.3 * rc) / rmax;
        std::vector<Eigen::Vector3d> v;
        for (const auto& p : star_mesh.vertices()) v.emplace_back(wide * p[0], wide * p[1], p[2] - zmin + 0.3 * rc);
        star_mesh = geometry::triangle_mesh::from_indexed(v, star_mesh.triangles(), "mixing star (lowered, widened)");
    }
    m.star = s.add_wall(star_mesh, steel, {}, "star");
    const double R = 0.375 * scale, column = 0.06 * scale, height = 0.30 * scale;
    s.add_wall(geometry::plane{u::xyz(0.0, 0.0, height) * u::metres, u::xyz(0.0, 0.0, -1.0)}, steel, {}, "lid");

    // 3 liquids: water and cement paste (liquid::water_cement_model(): type 1 is the paste,
    // tau0 = 20 Pa, mu_p = 0.1 Pa s); cement grains of 10 um take up water (eq. 1), gravel
    // grains are the simulated particles themselves
    // Cohesion scaled by the Bond number: a simulated particle stands for many small real
    // grains, whose bridges are strong against their weight; the surface tension is raised by
    // --bond-scale so that the bridges hold the coarse particles as they hold the real grains.
    auto liquids = liquid::water_cement_model();
    const double bond = o.bond_scale;
    for (auto& t : liquids.types) t.surface_tension = bond * t.surface_tension.value();
    s.set_liquids(liquids);
    transfer::parameters tp;
    tp.adhesion_volume = 0.05 * 4.0 / 3.0 * M_PI * rc * rc * rc * u::cubic_metres;
    tp.exchange_fraction = o.exchange * u::si::hertz;
    tp.reference_shear_rate = 10.0 * u::si::hertz;
    // a cement particle is paste once it holds 95 % of what it can take up: the shear exchange
    // keeps a wet mix just below full (it passes liquid on to drier neighbours)
    tp.suspension_saturation = o.suspension_saturation;
    s.set_transfer(tp);
    s.set_transfer_interval(10);
    // Time scaling: a cement bed's permeability is ~1e-13 m^2; the demo's 1e-8 lets the water
    // soak in within its seconds of mixing (the paper mixes for a minute). --permeability sets it.
    s.set_absorption(cement, {o.permeability * u::square_metres, liquid::cement_example(), 1e-5 * u::metres});
    s.set_absorption(gravel, {1e-10 * u::square_metres, liquid::gravel_example(), rg * u::metres});
    s.set_suspension_material(cement, paste, 1);
    // a bridge holds a fifth of the films it joins (the rest wets the particles' surfaces)
    s.set_bridges({.bridge_share = 0.2});
    s.set_suspension({.regularisation = 0.05 * u::seconds, .min_layer = 0.05 * rc * u::metres});

    // 4 the dry premix: a jittered lattice in the annulus, gravel and cement at random
    // (equal solid volumes), falling in
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> jit(-0.05, 0.05), pick(0.0, 1.0);
    const double a = 2.2 * rg, vg = std::pow(rg, 3), vc = std::pow(rc, 3);
    const double p_gravel = vc / (vg + vc);  // equal solid volume of each
    for (double z = rg + 0.002; z < fill * 1.7; z += a)
        for (double x = -R; x <= R; x += a)
            for (double y = -R; y <= R; y += a) {
                const double rho = std::hypot(x, y);
                if (rho > R - 1.3 * rg || rho < column + 1.3 * rg) continue;
                const bool g = pick(rng) < p_gravel;
                const double r = g ? rg : rc;
                // not in or by the star's bars and paddles (closed boxes at most 12 mm thick)
                if (star_mesh.distance(geometry::vec3d(x, y, z), r + 0.012 * scale + 0.002) < 1e9) continue;
                s.add_particle({u::xyz(x + jit(rng) * r, y + jit(rng) * r, z) * u::metres, r * u::metres, g ? gravel : cement});
                m.capacity += g ? liquid::gravel_example().of_particle(rg, rg) : liquid::cement_example().of_particle(rc, 1e-5);
                ++(g ? m.gravel_count : m.cement_count);
            }

    // 5 water: droplets over the annulus, from four boxes around the column (a droplet made
    // inside the closed column would fall through the pan's open foot)
    transfer::injector<2> in;
    in.flow_rate = units::flow_rate{o.water * m.capacity / t_water / 4 * 1000.0 * u::litres_per_second};
    in.droplet_radius = (o.droplet_radius > 0 ? o.droplet_radius : rg) * u::metres;
    in.material = water;
    in.composition = {1.0, 0.0};
    in.start = (t_settle + t_dry) * u::seconds;
    in.end = (t_settle + t_dry + t_water) * u::seconds;
    in.velocity = u::xyz(0.0, 0.0, -0.5) * u::metres_per_second;
    const double z0 = fill * 1.7 + 0.01, z1 = std::min(height - rc, fill * 1.7 + 0.04);
    const double near = column + 2 * rc, far = 0.8 * (R - 2 * rc), side = 0.3 * R;
    for (int q = 0; q < 4; ++q) {  // +x, +y, -x, -y
        const double c = q % 2 == 0 ? 1.0 : 0.0, sn = 1.0 - c, sign = q < 2 ? 1.0 : -1.0;
        const Eigen::Vector3d a = sign * (c * Eigen::Vector3d(near, -side, 0) + sn * Eigen::Vector3d(-side, near, 0));
        const Eigen::Vector3d b = sign * (c * Eigen::Vector3d(far, side, 0) + sn * Eigen::Vector3d(side, far, 0));
        in.region_lo = u::xyz(std::min(a[0], b[0]), std::min(a[1], b[1]), z0) * u::metres;
        in.region_hi = u::xyz(std::max(a[0], b[0]), std::max(a[1], b[1]), z1) * u::metres;
        in.seed = std::uint64_t(q + 1);
        s.add_injector(in);
    }

    // 0.2 of the Rayleigh step (the scene's limit), not 0.3: at 0.3 a moist grain on the pan
    // floor with several contacts spun up (700 rad/s) with contact forces alternating each step,
    // the signature of an unstable explicit step (the rotation and the neighbours raise the
    // tangential mode above the one-contact frequency the Rayleigh time stands for)
    s.set_time_step(0.2 * s.critical_time_step());
    s.neighbour_search().set_skin((o.skin > 0 ? o.skin : rc) * u::metres);
}

/// The star turns at o.rpm about the pan axis from now on.
inline void start_star(mixer& m, const options& o) {
    geometry::rigid_motion turn;
    turn.angular_velocity = u::xyz(0.0, 0.0, o.rpm * 2 * M_PI / 60.0) * u::radians_per_second;
    m.s.set_wall_motion(m.star, turn);
}

}  // namespace wetdem::examples::concrete
