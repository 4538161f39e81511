// rheometer: a virtual rheometer for the suspension contacts (paper section 4.2, eq. 4).
//
// The default cell (--cell lees-edwards, shear_box.hpp) is a periodic box of suspension particles
// in Lees-Edwards shear: homogeneous simple shear at each imposed rate, the shear stress from the
// box's virial, a straight-line Bingham fit. The compensation below applies to both cells.
//
// --cell couette: suspension particles (a solid core in a liquid film of cement paste) fill the gap between two
// coaxial cylinders; the outer one turns (--turn inner: the inner one), the other stands, and
// smooth end plates close the gap (the liquid slips over them). In steady flow the torque T on
// a cylinder crosses every cylinder of radius rho, so the shear stress there is
// tau(rho) = T / (2 pi rho^2 H). The particles' angular velocity in radial bins gives how much
// the interior of the gap (the layer at each wall left out) turns; a Bingham fluid between r0
// and r1 turns by T / (4 pi H mu_p) (1/r0^2 - 1/r1^2) - (tau0 / mu_p) ln(r1 / r0) (Reiner and
// Riwlin), so a fit over the rates gives the yield stress and plastic viscosity of the
// simulated material.
//
// The compensation (the paper's "compensational" Bingham model, Figure 10). Eq. (4) takes the
// contact's shear rate over the liquid layer h between the cores, and its force through Rumpf's
// relation with the pair's own solid share phi = (core / outer)^3. A packing sheared at gammadot
// then carries (docs/suspension.md, affine shear, bond normals uniform on the sphere, particles
// spinning with the vorticity):
//   tau = F_tau tau0_c + F_mu mu_c gammadot,
//   F_tau = f_tau (1/V) sum_c A_c d_c / 3,    F_mu = f_mu (1/V) sum_c A_c d_c^2 / h_c / 3,
// summed over the contacts of the packing at rest (A_c = 4 pi r^2 / (phi k) of eq. (4), d_c the
// centre distance), with the sphere averages f_tau = 0.890, f_mu = 3/10 (computed below). With
// contact parameters tau0_c = tau0 / F_tau and mu_c = mu_p / F_mu the material should flow as the
// wanted Bingham fluid (tau0, mu_p): the rheometer checks how well this a-priori compensation
// holds in the real, disordered, non-affine flow. --no-compensation gives the contacts tau0 and
// mu_p themselves and shows how far the raw law is off.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <wetdem/wetdem.hpp>

#include "../common/cli.hpp"

namespace {
const char* help = R"(usage: rheometer [options]          (SI units)

  --cell lees-edwards|couette  the cell: a periodic box sheared by Lees-Edwards images (default),
                          or the Couette gap between two coaxial cylinders
  --box B                 edge of the periodic box in mean outer diameters (default 10)

  --yield-stress T0       wanted yield stress of the suspension (Pa, default 20)
  --plastic-viscosity MU  wanted plastic viscosity (Pa s, default 1)
  --rates LIST            shear rates, comma-separated (1/s, default 5,10,20): imposed on the box, or
                          the turning wall's speed over the gap (nominal) in the Couette cell
  --strain S              shear strain per rate; the second half is measured (default 3)
  --core-radius R         mean core radius (m, default 3e-3; uniform +-10 %)
  --gap G                 Couette: gap in mean particle diameters (default 6)
  --inner-radius RI       Couette: inner cylinder radius in mean diameters (default 12)
  --height H              Couette: distance of the end plates in mean diameters (default 2)
  --packing PHI           outer-sphere packing fraction at the start (default 0.55)
  --density RHO           particle density (kg/m^3, default 2000)
  --youngs E              Young's modulus of the particles (Pa, default 2e4)
  --regularisation M      Papanastasiou m (s; default 5 / the slowest contact shear rate, taken
                          as 0.5 d/h times the slowest shear rate: imposed in the box, in the
                          Couette cell the interior's, 0.35 of the slowest nominal rate)
  --turn outer|inner      Couette: which cylinder turns (default outer: the centrifugal force then
                          presses the grains onto the driving wall instead of pulling them off it)
  --no-compensation       contacts get the wanted tau0 and mu_p as they are
  --restitution E         box only: restitution of the normal contacts while shearing (default 0.3)
  --calibrate             box only: a calibration run on another packing (seed + 1000) first; its
                          fit over its contacts' parameters gives the factors a = tau0_1 / tau0_c
                          and b = mu_1 / mu_c, and the measured run's contacts get tau0 / a, mu_p / b
  --calibration-runs K    box only: K calibration runs on packing 1 (default 1); after the first,
                          Broyden steps on the map from the contacts' (tau0, mu_p) to the fitted ones
  --contact-yield-stress T0c, --contact-plastic-viscosity MUc
                          box only: the contacts' parameters themselves (Pa, Pa s), e.g. from an
                          earlier --calibrate run; the fit is still compared with the wanted ones
  --preshear P            box only: strain P at the first rate before the first measured one
                          (default 0), so that the flowing structure forms first
  --polydispersity P      box only: core radii uniform in core-radius (1 +- P) (default 0.1)
  --strains LIST          box only: the strain of each rate, comma-separated (overrides --strain;
                          the second half of each is measured)
  --time-step-safety S    box only: the step as a fraction S in (0, 1) of the packing's viscous
                          bound (Gershgorin over the contacts at rest; default 0.3)
  --films elastic|layer   box only: how two suspension particles meet (wet_contact::film_contact):
                          elastic (default) the dry law on the outer spheres and eq. (4) on the
                          slip; layer the dry law on the cores and eq. (4) on the whole relative
                          velocity, the only force of a film-film contact (Figure 6)
  --verbose               the pressing, relaxation and angular velocity profiles on stderr
  --threads T             threads (default 1)
  --seed S                packing seed (default 1)

Output: one JSON object: cell, rates, shear_rate and shear_stress (measured, one point per rate:
in the box the slope of the velocity profile and the xy stress, contacts and momentum flux,
averaged over the second half of the strain, with shear_stress_error the standard error from ten
blocks, and yield_stress and plastic_viscosity a straight-line fit over the imposed rates; in
the Couette cell one point per rate whose gap interior flows: the shear rate across the interior
and the stress at its mean radius, 1/s and Pa), rate_of_point (the nominal rate of each point), unyielded_rates (rates
left out: part of the interior did not flow), creeping_rates (rates left out: the regularised
yield term has not reached tau0 at the contacts, m gammadot_c < 4), yield_stress and plastic_viscosity (fitted to the
interior's turning with the Reiner-Riwlin relation of a Bingham fluid), wanted_yield_stress, wanted_plastic_viscosity, yield_stress_error and
plastic_viscosity_error (relative), contact_yield_stress, contact_plastic_viscosity,
F_tau, F_mu, mean_d_over_h, packing, coordination, particles, steps, dt,
particle_steps_per_second; the box adds strains (per rate), box (edge, m), time_step_safety,
calibrated, calibration_yield_factor and
calibration_viscosity_factor (a, b), calibration_yield_stress, calibration_plastic_viscosity and
calibration_shear_stress (the last calibration run's fit and points; NaN and [] without one),
contacts_given, calibration_runs, and per calibration run calibration_contact_yield_stress,
calibration_contact_plastic_viscosity, calibration_fit_yield_stress, calibration_fit_plastic_viscosity.
)";
using namespace wetdem;
namespace u = wetdem::units;
using rheo_scene = scene<contact::hertz_mindlin<>, transfer::paper_model<2>, wet_contact::bridges_and_suspension>;

/// Sphere averages of the eq. (4) stress of a bond network in affine simple shear v = gammadot y
/// e_x, particles spinning with the vorticity (omega = -gammadot/2 e_z), lever d: the yield
/// factor f_tau = 3 <(-u_t,x / |u_t|) n_y> and the viscous one f_mu = 3 <(-u_t,x / (gammadot d)) n_y>,
/// u_t the contact slip. Midpoint quadrature over the sphere. (Without spin: 4/pi and 4/5.)
/// `layer` (film_contact::layer): the law acts on the whole slip u, not on its tangential part.
std::pair<double, double> isotropic_spinning_factors(bool layer = false, int n = 800) {
    double fy = 0, fv = 0, wsum = 0;
    for (int a = 0; a < n; ++a) {
        const double th = (a + 0.5) * std::numbers::pi / n, st = std::sin(th);
        for (int b = 0; b < 2 * n; ++b) {
            const double ph = (b + 0.5) * std::numbers::pi / n;
            const double nx = st * std::cos(ph), ny = st * std::sin(ph), nz = std::cos(th);
            const double ux = -ny / 2, uy = -nx / 2;  // slip over gammadot d: translation + spin
            const double un = ux * nx + uy * ny;
            const double tx = layer ? ux : ux - un * nx, ty = layer ? uy : uy - un * ny, tz = layer ? 0.0 : -un * nz;
            const double m = std::sqrt(tx * tx + ty * ty + tz * tz);
            if (m > 0) fy += st * (-tx / m * ny);
            fv += st * (-tx * ny);
            wsum += st;
        }
    }
    return {3 * fy / wsum, 3 * fv / wsum};
}

/// The interior's shear rate over the nominal one (outer cylinder turning): the walls slip.
constexpr double interior_share = 0.35;
/// A point is on the flow curve only where the regularised yield term has reached
/// 1 - e^-creep_reach of tau0 at the contacts (m gammadot_c >= creep_reach); below, the law
/// creeps and the stress falls short of tau0 + mu_p gammadot.
constexpr double creep_reach = 4.0;

struct geometry_si {
    double rc, d_mean, r_in, r_out, height;
};

struct grain {
    Eigen::Vector3d x;
    double core;
};

/// The paste both cells share: cement-paste films with (tau0, mu_p) at the contacts, no
/// transfer (the paste is mixed already), the suspension law with regularisation m and layer
/// floor h_min.
template <class Scene>
void set_paste(Scene& s, material_id grain_mat, double tau0, double mu_p, double m, double h_min,
               wet_contact::film_contact films = wet_contact::film_contact::elastic) {
    auto liquids = liquid::water_cement_model();
    liquids.types[1].yield_stress = tau0 * u::pascals;
    liquids.types[1].plastic_viscosity = mu_p * u::pascal_seconds;
    s.set_liquids(liquids);
    s.set_absorption(grain_mat, {1e-13 * u::square_metres, liquid::cement_example(), 1e-5 * u::metres});
    s.set_transfer_interval(std::size_t(1) << 40);
    s.set_suspension({.regularisation = m * u::seconds, .min_layer = h_min * u::metres, .films = films});
}
/// The grains, each in a film of cement paste at its capacity.
template <class Scene>
void add_paste_grains(Scene& s, const std::vector<grain>& grains, material_id grain_mat) {
    for (const auto& p : grains) {
        const double cap = liquid::cement_example().of_particle(p.core, 1e-5);
        s.add_particle({u::xyz(p.x[0], p.x[1], p.x[2]) * u::metres, p.core * u::metres, grain_mat},
                       {cap * u::cubic_metres, {0.6, 0.4}, 1e-5 * u::metres});
    }
    s.set_max_initial_overlap(0.6);
}

/// Builds the rheometer with paste parameters (tau0, mu_p) at the contacts.
void build(rheo_scene& s, const geometry_si& g, const std::vector<grain>& grains, double tau0, double mu_p, double m,
           double density, double youngs, wall_id& inner, wall_id& outer, wall_id& top, double top_height) {
    const auto grain_mat = s.add_material({density * u::kilograms_per_cubic_metre, youngs * u::pascals, 0.3, "paste grain"});
    const auto steel = s.add_material({density * u::kilograms_per_cubic_metre, youngs * u::pascals, 0.3, "steel"});
    // no dry friction: the liquid layer carries the shear (eq. 4)
    s.set_default_interaction({.restitution = 0.3, .friction = 0.0});
    set_paste(s, grain_mat, tau0, mu_p, m, 0.05 * g.rc);
    inner = s.add_wall(geometry::cylinder{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0), g.r_in * u::metres,
                                          geometry::cylinder::side::outside},
                       steel, {}, "inner cylinder");
    outer = s.add_wall(geometry::cylinder{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0), g.r_out * u::metres,
                                  geometry::cylinder::side::inside},
               steel, {}, "outer cylinder");
    const auto bottom = s.add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, steel, {}, "bottom");
    top = s.add_wall(geometry::plane{u::xyz(0.0, 0.0, top_height) * u::metres, u::xyz(0.0, 0.0, -1.0)}, steel, {}, "top");
    s.set_liquid_slip(bottom);
    s.set_liquid_slip(top);
    add_paste_grains(s, grains, grain_mat);
}

std::vector<double> parse_list(const std::string& t) {
    std::vector<double> v;
    std::stringstream ss(t);
    for (std::string item; std::getline(ss, item, ',');) v.push_back(std::stod(item));
    return v;
}

/// Contacts of a packing (outer spheres overlapping): coordination per particle and the sums of
/// eq. (4)'s A d and A d^2 / h over the cell's volume V, with the viscous step bound.
struct structure {
    double sum_Ad = 0, sum_Ad2h = 0, mean_k = 0, mean_dh = 0, packing = 0;
    double max_damping_rate = 0;  ///< max over particles of sum_c A_c / h_c / m (per unit viscosity)
    std::size_t contacts = 0;
};
/// `separation(i, j)`: x_j - x_i (in a periodic box, to the nearest image); `walls(i)`: the walls
/// i's outer sphere overlaps, counted as neighbours.
template <class Scene, class Separation, class Walls>
structure measure_bonds(const Scene& s, double V, double h_min, Separation separation, Walls walls) {
    const auto& p = s.particles();
    const auto& r = p.template column<field::radius>();
    const auto& c = p.template column<field::core_radius>();
    const std::size_t n = p.size();
    std::vector<int> k(n, 0);
    struct bond {
        std::size_t i, j;
        double d, h;
    };
    std::vector<bond> bonds;
    double vol = 0;
    for (std::size_t i = 0; i < n; ++i) {
        vol += 4.0 / 3.0 * std::numbers::pi * std::pow(double(r[i]), 3);
        k[i] += walls(i);
        for (std::size_t j = i + 1; j < n; ++j) {
            const double d = separation(i, j).norm();
            if (d < r[i] + r[j]) {
                ++k[i];
                ++k[j];
                const double h = std::max((r[i] - c[i]) + (r[j] - c[j]) - (r[i] + r[j] - d), h_min);
                bonds.push_back({i, j, d, h});
            }
        }
    }
    structure st;
    std::vector<double> row(n, 0.0);
    for (const auto& b : bonds) {
        const double ri = r[b.i], rj = r[b.j], ci = c[b.i], cj = c[b.j];
        const double phi = (ci * ci * ci + cj * cj * cj) / (ri * ri * ri + rj * rj * rj);
        const double A = contact::suspension::rumpf_area(contact::suspension::rumpf_radius(ri, rj), phi,
                                                         std::max(1.0, 0.5 * (k[b.i] + k[b.j])));
        st.sum_Ad += A * b.d / V;
        st.sum_Ad2h += A * b.d * b.d / b.h / V;
        st.mean_dh += b.d / b.h;
        row[b.i] += A / b.h;
        row[b.j] += A / b.h;
    }
    const auto& mass = p.template column<field::mass>();
    for (std::size_t i = 0; i < n; ++i) st.max_damping_rate = std::max(st.max_damping_rate, row[i] / double(mass[i]));
    st.contacts = bonds.size();
    st.mean_dh /= double(std::max<std::size_t>(1, bonds.size()));
    double ks = 0;
    for (int v : k) ks += v;
    st.mean_k = ks / double(std::max<std::size_t>(1, n));
    st.packing = vol / V;
    return st;
}
/// The Couette gap: the cylinders count as neighbours, the end plates (liquid slip) do not.
structure measure_structure(const rheo_scene& s, const geometry_si& g, double h_min) {
    const auto& x = s.particles().column<field::position>();
    const auto& r = s.particles().column<field::radius>();
    const double V = std::numbers::pi * (g.r_out * g.r_out - g.r_in * g.r_in) * g.height;
    return measure_bonds(
        s, V, h_min, [&](std::size_t i, std::size_t j) { return x[j] - x[i]; },
        [&](std::size_t i) {
            const double rho = std::hypot(double(x[i][0]), double(x[i][1]));
            return int(rho - g.r_in < r[i]) + int(g.r_out - rho < r[i]);
        });
}

/// What both cells report of the fit and of the compensation.
struct bingham_report {
    double yield_stress, plastic_viscosity, wanted_yield_stress, wanted_plastic_viscosity;
    bool compensated;
    double contact_yield_stress, contact_plastic_viscosity, F_tau, F_mu, f_tau, f_mu;
    structure st;
    double regularisation;
};
void add_bingham(examples::json_object& out, const bingham_report& b) {
    const double t0 = b.wanted_yield_stress, mu = b.wanted_plastic_viscosity;
    out.add("yield_stress", b.yield_stress)
        .add("plastic_viscosity", b.plastic_viscosity)
        .add("wanted_yield_stress", t0)
        .add("wanted_plastic_viscosity", mu)
        .add("yield_stress_error", t0 > 0 ? (b.yield_stress - t0) / t0 : b.yield_stress)
        .add("plastic_viscosity_error", (b.plastic_viscosity - mu) / mu)
        .add("compensated", b.compensated)
        .add("contact_yield_stress", b.contact_yield_stress)
        .add("contact_plastic_viscosity", b.contact_plastic_viscosity)
        .add("F_tau", b.F_tau)
        .add("F_mu", b.F_mu)
        .add("f_tau", b.f_tau)
        .add("f_mu", b.f_mu)
        .add("mean_d_over_h", b.st.mean_dh)
        .add("packing", b.st.packing)
        .add("coordination", b.st.mean_k)
        .add("regularisation", b.regularisation);
}

}  // namespace

#include "shear_box.hpp"

int main(int argc, char** argv) try {
    const examples::cli args(argc, argv, help,
                             {"yield-stress", "plastic-viscosity", "rates", "strain", "core-radius", "gap", "inner-radius",
                              "height", "packing", "density", "youngs", "regularisation", "threads", "seed", "turn", "cell",
                              "box", "restitution", "films", "calibration-runs",
                              "contact-yield-stress", "contact-plastic-viscosity", "preshear", "polydispersity", "time-step-safety", "strains"},
                             {"no-compensation", "verbose", "calibrate"});
    const bool verbose = args.has("verbose");
    const std::string turning = args.text("turn", "outer");
    if (turning != "outer" && turning != "inner") args.fail("--turn expects outer or inner, got '" + turning + "'");
    const bool turn_outer = turning == "outer";
    const auto t_start = std::chrono::steady_clock::now();
    const double tau0 = check::non_negative("yield-stress", args.number("yield-stress", 20.0));
    const double mu_p = check::positive("plastic-viscosity", args.number("plastic-viscosity", 1.0));
    const std::vector<double> rates = parse_list(args.text("rates", "5,10,20"));
    for (double q : rates) check::positive("rates", q);
    const double strain = check::positive("strain", args.number("strain", 3.0));
    const double rc = check::positive("core-radius", args.number("core-radius", 3e-3));
    const double density = check::positive("density", args.number("density", 2000.0));
    const double youngs = check::positive("youngs", args.number("youngs", 2e4));
    const double packing = check::open_interval("packing", args.number("packing", 0.55), 0.0, 1.0, "(0, 1)");
    set_threads(int(args.integer("threads", 1)));
    parallel_min_particles = 0;
    const bool compensate = !args.has("no-compensation");
    const std::string cell = args.text("cell", "lees-edwards");
    if (cell != "lees-edwards" && cell != "couette") args.fail("--cell expects lees-edwards or couette, got '" + cell + "'");
    const std::string film_arg = args.text("films", "elastic");
    if (film_arg != "elastic" && film_arg != "layer") args.fail("--films expects elastic or layer, got '" + film_arg + "'");
    const bool films = film_arg == "layer";
    if (films && cell != "lees-edwards") args.fail("--films layer is implemented for --cell lees-edwards only");
    if (cell == "lees-edwards") {
        shear_box::options o{tau0, mu_p, strain, rc, density, youngs, packing, args.number("regularisation", 0.0), rates,
                             check::positive("box", args.number("box", 10.0)), compensate, verbose,
                             std::uint64_t(args.integer("seed", 1)), args.has("calibrate"),
                             args.number("restitution", 0.3) /* the scene checks (0, 1] */, films,
                             int(args.integer("calibration-runs", 1))};
        if (o.calibration_runs < 1) args.fail("--calibration-runs expects at least 1");
        o.preshear = check::non_negative("preshear", args.number("preshear", 0.0));
        o.spread = args.number("polydispersity", 0.1);
        if (args.has("strains")) {
            o.strains = parse_list(args.text("strains", ""));
            if (o.strains.size() != rates.size())
                args.fail("--strains expects one strain per rate: " + std::to_string(o.strains.size()) + " for " +
                          std::to_string(rates.size()) + " rates");
            for (double q : o.strains) check::positive("strains", q);
        }
        o.step_safety = check::open_interval("time-step-safety", args.number("time-step-safety", 0.3), 0.0, 1.0, "(0, 1)");
        if (!(o.spread >= 0 && o.spread < 0.5)) args.fail("--polydispersity expects a number in [0, 0.5), got " + std::to_string(o.spread));
        if (args.has("contact-yield-stress") != args.has("contact-plastic-viscosity"))
            args.fail("--contact-yield-stress and --contact-plastic-viscosity go together");
        if (args.has("contact-yield-stress")) {
            if (o.calibrate) args.fail("--contact-yield-stress gives the contacts: no --calibrate with it");
            o.contact_tau0 = check::positive("contact-yield-stress", args.number("contact-yield-stress", 0.0));
            o.contact_mu = check::positive("contact-plastic-viscosity", args.number("contact-plastic-viscosity", 0.0));
        }
        return shear_box::run(o, t_start);
    }

    // geometry in mean outer diameters; the film of a grain at its capacity: outer = core 1.85^(1/3)
    const double outer_ratio = std::cbrt(1.0 + liquid::cement_example().of_particle(1.0, 1e-5) / (4.0 / 3.0 * std::numbers::pi));
    geometry_si g{};
    g.rc = rc;
    g.d_mean = 2 * rc * outer_ratio;
    g.r_in = check::positive("inner-radius", args.number("inner-radius", 12.0)) * g.d_mean;
    g.r_out = g.r_in + check::positive("gap", args.number("gap", 6.0)) * g.d_mean;
    g.height = check::positive("height", args.number("height", 2.0)) * g.d_mean;

    // grains at random in the annulus (random sequential placement with overlaps allowed up to
    // a fraction, then pushed apart by the contacts while the suspension relaxes at rest)
    std::mt19937_64 rng(std::uint64_t(args.integer("seed", 1)));
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const double V = std::numbers::pi * (g.r_out * g.r_out - g.r_in * g.r_in) * g.height;
    std::vector<grain> grains;
    const double mean_cube = rc * rc * rc * (1 + 0.01);  // <c^3> of c uniform in rc (1 +- 0.1)
    const std::size_t want = std::size_t(packing * V / (4.0 / 3.0 * std::numbers::pi * mean_cube * std::pow(outer_ratio, 3)));
    // a loose simple-cubic lattice (no overlaps) in a taller cell; the top plate then presses
    // it down to the cell height (the relaxation below)
    const double a = 1.12 * 1.1 * g.d_mean;
    double top0 = 0;
    for (int iz = 0; grains.size() < want; ++iz) {
        top0 = (iz + 1) * a;
        for (double x = -g.r_out; x <= g.r_out && grains.size() < want; x += a)
            for (double y = -g.r_out; y <= g.r_out && grains.size() < want; y += a) {
                const double core = rc * (0.9 + 0.2 * uni(rng));
                const Eigen::Vector3d p(x + 0.02 * a * (uni(rng) - 0.5), y + 0.02 * a * (uni(rng) - 0.5), (iz + 0.5) * a);
                const double rho = std::hypot(p[0], p[1]);
                if (rho < g.r_in + 0.5 * a || rho > g.r_out - 0.5 * a) continue;
                grains.push_back({p, core});
            }
    }

    // 1 relax at rest with a liquid of no strength (an elastic, frictionless packing: its step
    // limit is the normal contacts'), then measure the packing
    const double h_min = 0.05 * rc;
    double m_reg = args.number("regularisation", 0.0);
    structure st;
    double dt_elastic = 0;
    {
        rheo_scene relax;
        wall_id inner{}, outer{}, top{};
        build(relax, g, grains, 0.0, 0.0, 1.0, density, youngs, inner, outer, top, top0);
        dt_elastic = relax.critical_time_step().value();
        relax.set_time_step(0.3 * dt_elastic * u::seconds);
        std::cerr << "relaxing " << grains.size() << " grains, dt " << relax.time_step() << " s\n";
        const double t_press = 0.3;
        relax.set_wall_motion(top, {u::xyz(0.0, 0.0, -(top0 - g.height) / t_press) * u::metres_per_second});
        for (std::size_t k = 0; k < std::size_t(t_press / relax.time_step()); k += 200) {
            relax.run(200);
            if (verbose) std::cerr << "  press t " << relax.time() << " KE " << relax.kinetic_energy().value() << "\n";
        }
        relax.set_wall_motion(top, geometry::rigid_motion{});
        for (int k = 0; k < 10; ++k) {
            relax.run(std::size_t(0.005 / relax.time_step()));
            if (verbose) std::cerr << "  t " << relax.time() << " s, kinetic energy " << relax.kinetic_energy().value() << " J\n";
        }
        const auto& x = relax.particles().column<field::position>();
        const auto& c = relax.particles().column<field::core_radius>();
        for (std::size_t i = 0; i < grains.size(); ++i) grains[i] = {x[i].template cast<double>().eigen(), double(c[i])};
        st = measure_structure(relax, g, h_min);
    }
    const auto [f_tau, f_mu] = isotropic_spinning_factors();
    const double F_tau = f_tau * st.sum_Ad / 3, F_mu = f_mu * st.sum_Ad2h / 3;
    const double tau0_c = compensate ? tau0 / F_tau : tau0, mu_c = compensate ? mu_p / F_mu : mu_p;
    // Papanastasiou m: the yield term reaches 1 - e^-5 of tau0 at the slowest contact shear rate,
    // about half the interior's shear rate times d/h (the contacts spinning with the flow); the
    // interior shears at about 0.35 of the nominal rate (the walls slip)
    const double slowest = *std::min_element(rates.begin(), rates.end());
    if (!(m_reg > 0)) m_reg = 5.0 / (0.5 * interior_share * slowest * st.mean_dh);
    // The viscous step limit of this packing: the contacts' damping c = A (mu_c + m tau0_c) / h
    // (the stiffest slope of the regularised law) summed over a particle's contacts, with 1/m +
    // r^2/I = 3.5/m per particle and both partners moving (Gershgorin): dt < 2 m / (7 sum c).
    // The scene's own bound assumes the worst of everything at once (h = h_min, k = 1, 12
    // contacts) and is a hundred times smaller here; this one uses the packing at rest, with a
    // safety factor 0.3 for layers that thin while it flows.
    const double dt_viscous = 0.3 * 2.0 / (7.0 * st.max_damping_rate * (mu_c + m_reg * tau0_c));
    // 2 shear at each rate in turn
    rheo_scene s;
    wall_id inner{}, outer{}, top{};
    build(s, g, grains, tau0_c, mu_c, m_reg, density, youngs, inner, outer, top, g.height);
    s.set_time_step(std::min(0.5 * dt_elastic, dt_viscous) * u::seconds, time_step_check::allow_unstable);
    const double dt = s.time_step();
    std::cerr << "shearing: contact tau0 " << tau0_c << " Pa, mu_p " << mu_c << " Pa s, m " << m_reg << " s, dt " << dt
              << " s, d/h " << st.mean_dh << ", k " << st.mean_k << ", packing "
              << st.packing << "\n";
    const double gap = g.r_out - g.r_in;
    const int nbins = int(std::round(gap / g.d_mean));
    std::vector<double> point_rate, point_gd, point_tau, unyielded, creeping, rr_dw, rr_x, rr_l;
    std::size_t steps = 0;
    for (double rate : rates) {
        // the nominal rate is the wall speed over the gap
        geometry::rigid_motion turn;
        turn.angular_velocity = u::xyz(0.0, 0.0, rate * gap / (turn_outer ? g.r_out : g.r_in)) * u::radians_per_second;
        s.set_wall_motion(turn_outer ? outer : inner, turn);
        const std::size_t n = std::size_t(strain / rate / dt);
        s.run(n / 2);
        std::vector<double> w_sum(nbins, 0), rho_sum(nbins, 0), cnt(nbins, 0);
        double torque = 0;
        int samples = 0;
        const std::size_t every = std::max<std::size_t>(1, n / 200);
        for (std::size_t k = n / 2; k < n; k += every) {
            s.run(every);
            const auto& x = s.particles().column<field::position>();
            const auto& v = s.particles().column<field::velocity>();
            for (std::size_t i = 0; i < s.particles().size(); ++i) {
                const double px = x[i][0], py = x[i][1], rho = std::hypot(px, py);
                const int b = std::clamp(int((rho - g.r_in) / gap * nbins), 0, nbins - 1);
                w_sum[b] += (px * v[i][1] - py * v[i][0]) / (rho * rho);
                rho_sum[b] += rho;
                cnt[b] += 1;
            }
            torque += std::abs(s.wall_torque(inner).si()[2]);
            ++samples;
        }
        steps += n;
        torque /= samples;
        const structure fs = measure_structure(s, g, h_min);
        std::cerr << "  flowing: k " << fs.mean_k << ", d/h " << fs.mean_dh << ", F_tau " << f_tau * fs.sum_Ad / 3
                  << ", F_mu " << f_mu * fs.sum_Ad2h / 3 << "\n";
        if (verbose)
            for (int b = 0; b < nbins; ++b)
                std::cerr << "  bin " << b << " rho " << rho_sum[b] / cnt[b] << " omega " << w_sum[b] / cnt[b]
                          << "\n";
        // one point per rate, over the interior of the gap (the layer at each wall left out):
        // gammadot = rho domega/drho between the first and the last interior bin, at their mean
        // radius, where tau = T / (2 pi rho^2 H). The gap is narrow (tau varies by
        // (R_o / R_i)^2 across it), so this is the flow curve at that radius.
        {
            const int b0 = 1, b1 = nbins - 2;
            const double w0 = w_sum[b0] / cnt[b0], w1 = w_sum[b1] / cnt[b1];
            const double r0 = rho_sum[b0] / cnt[b0], r1 = rho_sum[b1] / cnt[b1];
            const double rho = 0.5 * (r0 + r1);
            const double gd = std::abs(rho * (w1 - w0) / (r1 - r0));
            const double tau = torque / (2 * std::numbers::pi * rho * rho * g.height);
            // every interior bin pair must flow: a plug (gammadot ~ 0, tau below the yield
            // stress) is not on the flow curve
            bool flows = true;
            for (int b = b0; b < b1; ++b) {
                const double wa = w_sum[b] / cnt[b], wb = w_sum[b + 1] / cnt[b + 1];
                const double ra = rho_sum[b] / cnt[b], rb = rho_sum[b + 1] / cnt[b + 1];
                if (!(std::abs(0.5 * (ra + rb) * (wb - wa) / (rb - ra)) > 0.2 * gd)) flows = false;
            }
            // the contacts' shear rate, about half the interior's times d/h (flowing packing)
            const double reach = m_reg * 0.5 * gd * fs.mean_dh;
            std::cerr << "  interior shear rate " << gd << " 1/s, stress " << tau << " Pa, m gammadot_c " << reach << "\n";
            if (flows && !(reach >= creep_reach)) {
                creeping.push_back(rate);
            } else if (flows) {
                point_rate.push_back(rate);
                point_gd.push_back(gd);
                point_tau.push_back(tau);
                // Reiner-Riwlin: a Bingham fluid between r0 and r1 turns by
                //   omega(r1) - omega(r0) = T / (4 pi H mu_p) (1/r0^2 - 1/r1^2) - tau0 / mu_p ln(r1 / r0)
                rr_dw.push_back(std::abs(w1 - w0));
                rr_x.push_back(torque / (4 * std::numbers::pi * g.height) * (1 / (r0 * r0) - 1 / (r1 * r1)));
                rr_l.push_back(std::log(r1 / r0));
            } else {
                unyielded.push_back(rate);
            }
        }
        std::cerr << "rate " << rate << " 1/s: torque " << torque << " N m, " << n << " steps\n";
    }
    // least squares of the Reiner-Riwlin relation, linear in p = 1/mu_p and q = tau0/mu_p:
    // delta omega = p X - q L
    double xx = 0, xl = 0, ll = 0, xw = 0, lw = 0;
    for (std::size_t k = 0; k < rr_dw.size(); ++k) {
        xx += rr_x[k] * rr_x[k];
        xl += rr_x[k] * rr_l[k];
        ll += rr_l[k] * rr_l[k];
        xw += rr_x[k] * rr_dw[k];
        lw += rr_l[k] * rr_dw[k];
    }
    // normal equations [xx -xl; -xl ll] [p q] = [xw -lw]
    const double det = xx * ll - xl * xl;
    const double pp = (xw * ll - xl * lw) / det, qq = (xw * xl - xx * lw) / det;
    const double mu_fit = rr_dw.size() >= 2 ? 1 / pp : std::numeric_limits<double>::quiet_NaN();
    const double tau_fit = rr_dw.size() >= 2 ? qq / pp : std::numeric_limits<double>::quiet_NaN();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    examples::json_object out;
    out.add("rates", rates)
        .add("shear_rate", point_gd)
        .add("shear_stress", point_tau)
        .add("rate_of_point", point_rate)
        .add("unyielded_rates", unyielded)
        .add("creeping_rates", creeping);
    add_bingham(out, {tau_fit, mu_fit, tau0, mu_p, compensate, tau0_c, mu_c, F_tau, F_mu, f_tau, f_mu, st, m_reg});
    out.add("particles", s.particles().size())
        .add("steps", steps)
        .add("dt", dt)
        .add("seconds", seconds)
        .add("particle_steps_per_second", double(steps) * double(s.particles().size()) / seconds);
    std::cout << out.str() << "\n";
    return 0;
} catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
}
