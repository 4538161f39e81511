// The rheometer's default cell: a periodic box with Lees-Edwards shear (boundary::lees_edwards).
// The suspension flows in homogeneous simple shear v_x = gammadot y at the imposed rate: no wall
// to slip on, no centrifugal force, no plug. The shear stress is the box's xy stress (the contact
// virial plus the grains' momentum flux), averaged over the second half of each rate's strain,
// and the Bingham fit is a straight line tau = tau0 + mu_p gammadot through the points.
// Included by main.cpp after its helpers (isotropic_spinning_factors, creep_reach, grain).
#pragma once

namespace {  // main.cpp's helpers live in its anonymous namespace
namespace shear_box {

using box_scene = wetdem::scene<wetdem::contact::hertz_mindlin<>, wetdem::transfer::paper_model<2>,
                                wetdem::wet_contact::bridges_and_suspension, wetdem::boundary::lees_edwards>;

struct options {
    double tau0, mu_p, strain, rc, density, youngs, packing, m_reg;
    std::vector<double> rates;
    double edge;  ///< box edge in mean outer diameters
    bool compensate, verbose;
    std::uint64_t seed;
    bool calibrate = false;  ///< a calibration run on another packing first (below)
    double restitution = 0.3;  ///< of the normal contacts
    bool layer = false;        ///< --films layer: wet_contact::film_contact::layer while shearing
    int calibration_runs = 1;  ///< runs of the calibration on packing 1 (Broyden steps after the first)
    /// --contact-yield-stress, --contact-plastic-viscosity: the contacts' parameters given (from
    /// an earlier calibration); 0: not given
    double contact_tau0 = 0, contact_mu = 0;
    double preshear = 0;  ///< --preshear: strain at the first rate before the first measured one
    double spread = 0.1;  ///< --polydispersity: core radii uniform in rc (1 +- spread)
    /// --strains: the strain of each rate (the second half measured); empty: strain at every rate
    std::vector<double> strains{};
    double step_safety = 0.3;  ///< --time-step-safety: fraction of the packing's viscous step bound
};

/// The suspension in the box [0, L)^3 with paste (tau0, mu_p) at the contacts.
inline void build(box_scene& s, double L, const std::vector<grain>& grains, double tau0, double mu_p, double m,
                  double density, double youngs, double rc, double rate, double restitution, bool layer = false) {
    const auto grain_mat = s.add_material({density * u::kilograms_per_cubic_metre, youngs * u::pascals, 0.3, "paste grain"});
    s.set_default_interaction({.restitution = restitution, .friction = 0.0});  // the liquid layer carries the shear
    set_paste(s, grain_mat, tau0, mu_p, m, 0.05 * rc, layer ? wet_contact::film_contact::layer : wet_contact::film_contact::elastic);
    s.set_lees_edwards(u::xyz(0, 0, 0) * u::metres, u::xyz(L, L, L) * u::metres, rate * u::per_second);
    add_paste_grains(s, grains, grain_mat);
}

/// The packing's contacts through the nearest images (main.cpp's measure_bonds; no walls).
inline structure measure(const box_scene& s, double h_min) {
    const auto& x = s.particles().column<field::position>();
    return measure_bonds(
        s, s.box_volume(), h_min,
        [&](std::size_t i, std::size_t j) {
            Eigen::Vector3d d = (x[j] - x[i]).template cast<double>().eigen();
            s.box().nearest(d);
            return d;
        },
        [](std::size_t) { return 0; });
}

/// Adds (dg) (y - y_c) e_x to every velocity and -dg/2 e_z to every spin: the affine part of a
/// change of the shear rate by dg, so that a new rate starts from its homogeneous flow.
inline void add_affine_shear(box_scene& s, double dg) {
    auto& v = s.particles().column<field::velocity>();
    auto& w = s.particles().column<field::angular_velocity>();
    const auto& x = s.particles().column<field::position>();
    const double yc = s.box().lo[1] + 0.5 * s.box().size[1];
    for (std::size_t i = 0; i < s.size(); ++i) {
        v[i][0] += dg * (double(x[i][1]) - yc);
        w[i][2] -= 0.5 * dg;
    }
}

/// A relaxed packing in the box: grains, edge, structure, elastic step limit.
struct packing {
    std::vector<grain> grains;
    double L = 0, dt_elastic = 0;
    structure st;
};

inline packing make_packing(const options& o, std::uint64_t seed) {
    const double outer_ratio = std::cbrt(1.0 + liquid::cement_example().of_particle(1.0, 1e-5) / (4.0 / 3.0 * std::numbers::pi));
    const double d_mean = 2 * o.rc * outer_ratio;
    // grains on a simple-cubic lattice in a box expanded so that no two touch; the box is then
    // compressed to L while the suspension relaxes with a liquid of no strength
    const double mean_cube = o.rc * o.rc * o.rc * (1 + o.spread * o.spread);  // <c^3> of c uniform in rc (1 +- spread)
    const double grain_volume = 4.0 / 3.0 * std::numbers::pi * mean_cube * std::pow(outer_ratio, 3);
    const int side = std::max(3, int(std::lround(o.edge * std::cbrt(o.packing / grain_volume) * d_mean)));
    // the edge that gives the packing with side^3 grains (close to --box diameters)
    const double L = std::cbrt(double(side * side * side) * grain_volume / o.packing);
    const double a0 = 1.12 * 1.1 * d_mean, L0 = std::max(L, side * a0);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::vector<grain> grains;
    for (int ix = 0; ix < side; ++ix)
        for (int iy = 0; iy < side; ++iy)
            for (int iz = 0; iz < side; ++iz) {
                const double a = L0 / side;
                const Eigen::Vector3d p((ix + 0.5 + 0.02 * (uni(rng) - 0.5)) * a, (iy + 0.5 + 0.02 * (uni(rng) - 0.5)) * a,
                                        (iz + 0.5 + 0.02 * (uni(rng) - 0.5)) * a);
                grains.push_back({p, o.rc * (1 - o.spread + 2 * o.spread * uni(rng))});
            }
    const double h_min = 0.05 * o.rc;
    structure st;
    double dt_elastic = 0;
    {
        box_scene relax;
        build(relax, L0, grains, 0.0, 0.0, 1.0, o.density, o.youngs, o.rc, 0.0, 0.3);
        dt_elastic = relax.critical_time_step().value();
        relax.set_time_step(0.3 * dt_elastic * u::seconds);
        std::cerr << "relaxing " << grains.size() << " grains in a periodic box, dt " << relax.time_step() << " s\n";
        const double t_press = 0.3;
        const std::size_t chunk = 200, chunks = std::max<std::size_t>(1, std::size_t(t_press / relax.time_step()) / chunk);
        const double f = std::pow(L / L0, 1.0 / double(chunks));
        for (std::size_t k = 0; k < chunks; ++k) {
            relax.scale_box(f);
            relax.run(chunk);
        }
        for (int k = 0; k < 10; ++k) {
            relax.run(std::size_t(0.005 / relax.time_step()));
            if (o.verbose) std::cerr << "  t " << relax.time() << " s, kinetic energy " << relax.kinetic_energy().value() << " J\n";
        }
        const auto& x = relax.particles().column<field::position>();
        const auto& c = relax.particles().column<field::core_radius>();
        for (std::size_t i = 0; i < grains.size(); ++i) grains[i] = {x[i].template cast<double>().eigen(), double(c[i])};
        st = measure(relax, h_min);
    }
    return {grains, L, dt_elastic, st};
}

/// One flow curve: a point per rate (imposed rate, profile slope, stress, its error) and the
/// straight-line fit.
struct flow_curve {
    std::vector<double> rate, slope, tau, err, creeping;
    double tau0 = std::numeric_limits<double>::quiet_NaN(), mu = std::numeric_limits<double>::quiet_NaN();
    std::size_t steps = 0, particles = 0;
    double dt = 0;
};

/// Shears the packing at each rate with contact parameters (tau0_c, mu_c) and regularisation m.
inline flow_curve shear(const options& o, const packing& pk, double tau0_c, double mu_c, double m_reg) {
    const auto& grains = pk.grains;
    const double L = pk.L, dt_elastic = pk.dt_elastic, h_min = 0.05 * o.rc;
    const structure& st = pk.st;
    const auto [f_tau, f_mu] = isotropic_spinning_factors(o.layer);
    // the viscous step bound of this packing (main.cpp: Gershgorin over the contacts at rest)
    const double dt_viscous = o.step_safety * 2.0 / (7.0 * st.max_damping_rate * (mu_c + m_reg * tau0_c));
    box_scene s;
    build(s, L, grains, tau0_c, mu_c, m_reg, o.density, o.youngs, o.rc, o.rates.front(), o.restitution, o.layer);
    s.set_time_step(std::min(0.5 * dt_elastic, dt_viscous) * u::seconds, time_step_check::allow_unstable);
    const double dt = s.time_step();
    std::cerr << "shearing: contact tau0 " << tau0_c << " Pa, mu_p " << mu_c << " Pa s, m " << m_reg << " s, dt " << dt
              << " s, d/h " << st.mean_dh << ", k " << st.mean_k << ", packing " << st.packing << "\n";
    flow_curve fc;
    auto& point_rate = fc.rate;
    auto& point_gd = fc.slope;
    auto& point_tau = fc.tau;
    auto& point_err = fc.err;
    auto& creeping = fc.creeping;
    std::size_t steps = 0;
    double previous = 0;
    if (o.preshear > 0) {  // not measured: the flowing structure forms and ages first
        const double rate = o.rates.front();
        s.set_shear_rate(rate * u::per_second);
        add_affine_shear(s, rate);
        previous = rate;
        const std::size_t n = std::size_t(o.preshear / rate / dt);
        s.run(n);
        steps += n;
        const structure ps = measure(s, h_min);
        std::cerr << "pre-shear: strain " << o.preshear << " at " << rate << " 1/s, d/h " << ps.mean_dh << ", k " << ps.mean_k
                  << "\n";
    }
    for (std::size_t q = 0; q < o.rates.size(); ++q) {
        const double rate = o.rates[q], strain = o.strains.empty() ? o.strain : o.strains[q];
        s.set_shear_rate(rate * u::per_second);
        add_affine_shear(s, rate - previous);
        previous = rate;
        const std::size_t n = std::size_t(strain / rate / dt);
        s.run(n / 2);
        // samples of the stress and of the velocity profile's slope over the second half; the
        // error of the mean from the scatter of ten block means
        const std::size_t every = std::max<std::size_t>(1, n / 400);
        std::vector<double> tau_samples;
        double slope_sum = 0, wet_sum = 0, kin_sum = 0, spin_sum = 0;
        for (std::size_t k = n / 2; k < n; k += every) {
            s.run(every);
            const Eigen::Matrix3d sigma = s.contact_stress() + s.kinetic_stress();
            tau_samples.push_back(0.5 * (sigma(0, 1) + sigma(1, 0)));
            const Eigen::Matrix3d wet = s.wet_contact_stress(), kin = s.kinetic_stress();
            wet_sum += 0.5 * (wet(0, 1) + wet(1, 0));
            kin_sum += 0.5 * (kin(0, 1) + kin(1, 0));
            const auto& x = s.particles().column<field::position>();
            const auto& v = s.particles().column<field::velocity>();
            const auto& m = s.particles().column<field::mass>();
            double my = 0, mm = 0;
            for (std::size_t i = 0; i < s.size(); ++i) {
                my += double(m[i]) * double(x[i][1]);
                mm += double(m[i]);
            }
            my /= mm;
            double syy = 0, syv = 0;
            for (std::size_t i = 0; i < s.size(); ++i) {
                const double dy = double(x[i][1]) - my;
                syy += double(m[i]) * dy * dy;
                syv += double(m[i]) * dy * double(v[i][0]);
            }
            slope_sum += syv / syy;
            const auto& w = s.particles().column<field::angular_velocity>();
            for (std::size_t i = 0; i < s.size(); ++i) spin_sum += double(w[i][2]) / double(s.size());
        }
        steps += n / 2 + (n - n / 2 + every - 1) / every * every;
        double tau = 0;
        for (double t : tau_samples) tau += t / double(tau_samples.size());
        const std::size_t blocks = 10, per = tau_samples.size() / blocks;
        double var = 0;
        for (std::size_t b = 0; b < blocks && per > 0; ++b) {
            double mb = 0;
            for (std::size_t q = b * per; q < (b + 1) * per; ++q) mb += tau_samples[q] / double(per);
            var += (mb - tau) * (mb - tau) / double(blocks - 1);
        }
        const double gd = slope_sum / double(tau_samples.size());
        const structure fs = measure(s, h_min);
        const double reach = m_reg * 0.5 * rate * fs.mean_dh;
        std::cerr << "rate " << rate << " 1/s: stress " << tau << " +- " << std::sqrt(var / double(blocks))
                  << " Pa, velocity profile slope " << gd << " 1/s, d/h " << fs.mean_dh << ", k " << fs.mean_k
                  << ", m gammadot_c " << reach << ", " << n << " steps\n";
        std::cerr << "  of it: suspension law " << wet_sum / double(tau_samples.size()) << " Pa, momentum flux "
                  << kin_sum / double(tau_samples.size()) << " Pa, the rest the normal contacts; mean spin "
                  << spin_sum / double(tau_samples.size()) / (-0.5 * rate) << " of the vorticity's\n";
        std::cerr << "  flowing F_tau " << f_tau * fs.sum_Ad / 3 << ", F_mu " << f_mu * fs.sum_Ad2h / 3
                  << ": eq. (4) in affine flow on this structure gives "
                  << f_tau * fs.sum_Ad / 3 * tau0_c + f_mu * fs.sum_Ad2h / 3 * mu_c * rate << " Pa\n";
        if (!(reach >= creep_reach)) {
            creeping.push_back(rate);
            continue;
        }
        point_rate.push_back(rate);
        point_gd.push_back(gd);
        point_tau.push_back(tau);
        point_err.push_back(std::sqrt(var / double(blocks)));
    }
    // least squares tau = tau0 + mu_p gammadot over the imposed rates
    double tau_fit = fc.tau0, mu_fit = fc.mu;
    if (point_rate.size() >= 2) {
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        const double k = double(point_rate.size());
        for (std::size_t q = 0; q < point_rate.size(); ++q) {
            sx += point_rate[q];
            sy += point_tau[q];
            sxx += point_rate[q] * point_rate[q];
            sxy += point_rate[q] * point_tau[q];
        }
        mu_fit = (k * sxy - sx * sy) / (k * sxx - sx * sx);
        tau_fit = (sy - mu_fit * sx) / k;
    }
    fc.tau0 = tau_fit;
    fc.mu = mu_fit;
    fc.steps = steps;
    fc.particles = s.size();
    fc.dt = dt;
    std::cerr << "fit: yield stress " << tau_fit << " Pa, plastic viscosity " << mu_fit << " Pa s\n";
    return fc;
}

inline std::vector<double> column_of(const std::vector<std::vector<double>>& rows, std::size_t c) {
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(r[c]);
    return v;
}

/// The a-priori compensation (main.cpp), or with --calibrate a calibration on another packing
/// first. Calibration run 1 on packing 1 (seed + 1000) has its contacts compensated a priori
/// and gives the material's (tau0_1, mu_1). With one run (--calibration-runs 1) the measured
/// run on packing 2 (the seed) gets tau0_c = tau0 / a, mu_c = mu_p / b with a = tau0_1 / tau0_c1,
/// b = mu_1 / mu_c1: that assumes the material's parameters scale with the contacts' ones. More
/// runs drop that assumption: Broyden's method on the map (tau0_c, mu_c) -> fitted (tau0, mu_p)
/// of packing 1, in relative variables, starting from that proportional Jacobian, each run a
/// secant update towards the wanted pair. The measured run on packing 2 then tests whether the
/// calibrated contacts carry over to another packing.
inline int run(const options& o, std::chrono::steady_clock::time_point t_start) {
    const auto [f_tau, f_mu] = isotropic_spinning_factors(o.layer);
    const double slowest = *std::min_element(o.rates.begin(), o.rates.end());
    // Papanastasiou m: the yield term reaches 1 - e^-5 of tau0 at the slowest contacts, about
    // half the imposed rate times d/h (the whole box shears at the imposed rate)
    auto regularisation = [&](const packing& pk) { return o.m_reg > 0 ? o.m_reg : 5.0 / (0.5 * slowest * pk.st.mean_dh); };
    auto a_priori = [&](const packing& pk) {
        const double F_tau = f_tau * pk.st.sum_Ad / 3, F_mu = f_mu * pk.st.sum_Ad2h / 3;
        return std::array<double, 4>{o.compensate ? o.tau0 / F_tau : o.tau0, o.compensate ? o.mu_p / F_mu : o.mu_p, F_tau, F_mu};
    };
    double a = 1, b = 1;
    flow_curve cal;
    double cal_tau0_c = 0, cal_mu_c = 0;
    std::vector<std::vector<double>> iterates;  // contact tau0, mu_p; fitted tau0, mu_p
    double next_tau0_c = 0, next_mu_c = 0;
    if (o.calibrate) {
        std::cerr << "calibration (seed " << o.seed + 1000 << ")\n";
        const packing p1 = make_packing(o, o.seed + 1000);
        const auto c1 = a_priori(p1);
        cal_tau0_c = c1[0];
        cal_mu_c = c1[1];
        const double m1 = regularisation(p1);
        // relative variables: contacts x = (tau0_c / tau0_c1, mu_c / mu_c1), material
        // y = (tau0_fit / tau0, mu_fit / mu_p); the wanted y is (1, 1)
        Eigen::Vector2d x(1.0, 1.0), x_last, y;
        Eigen::Matrix2d J;
        for (int run = 0; run < o.calibration_runs; ++run) {
            const double tc = x[0] * cal_tau0_c, mc = x[1] * cal_mu_c;
            cal = shear(o, p1, tc, mc, m1);
            if (!(cal.tau0 > 0) || !(cal.mu > 0))
                throw std::runtime_error("calibration run " + std::to_string(run + 1) + ": the fit (yield stress " +
                                         std::to_string(cal.tau0) + " Pa, plastic viscosity " + std::to_string(cal.mu) +
                                         " Pa s) is not a Bingham line");
            const Eigen::Vector2d y_new(cal.tau0 / o.tau0, cal.mu / o.mu_p);
            iterates.push_back({tc, mc, cal.tau0, cal.mu});
            if (run == 0) {
                J = Eigen::Vector2d(y_new[0] / x[0], y_new[1] / x[1]).asDiagonal();  // proportional
                a = cal.tau0 / tc;
                b = cal.mu / mc;
            } else {
                const Eigen::Vector2d dx = x - x_last;
                J += (y_new - y - J * dx) * dx.transpose() / dx.squaredNorm();  // Broyden's update
            }
            y = y_new;
            std::cerr << "calibration run " << run + 1 << ": contacts " << tc << " Pa, " << mc << " Pa s -> material "
                      << cal.tau0 << " Pa, " << cal.mu << " Pa s\n";
            // the next contacts: J dx = (1, 1) - y, the step halved while it leaves x > 0
            Eigen::Vector2d dx = J.fullPivLu().solve(Eigen::Vector2d(1.0, 1.0) - y);
            if (!dx.allFinite()) throw std::runtime_error("calibration: singular Jacobian after run " + std::to_string(run + 1));
            while (!((x + dx).minCoeff() > 0.05 * x.minCoeff())) dx *= 0.5;
            x_last = x;
            x += dx;
        }
        next_tau0_c = x[0] * cal_tau0_c;
        next_mu_c = x[1] * cal_mu_c;
        std::cerr << "calibrated contacts: yield stress " << next_tau0_c << " Pa, plastic viscosity " << next_mu_c << " Pa s\n";
    }
    const packing pk = make_packing(o, o.seed);
    const structure& st = pk.st;
    const double L = pk.L;
    const auto c = a_priori(pk);
    const double F_tau = c[2], F_mu = c[3];
    const bool given = o.contact_tau0 > 0 || o.contact_mu > 0;
    const double tau0_c = given ? o.contact_tau0 : o.calibrate ? next_tau0_c : c[0];
    const double mu_c = given ? o.contact_mu : o.calibrate ? next_mu_c : c[1];
    const double m_reg = regularisation(pk);
    const flow_curve fc = shear(o, pk, tau0_c, mu_c, m_reg);
    const auto& point_rate = fc.rate;
    const auto& point_gd = fc.slope;
    const auto& point_tau = fc.tau;
    const auto& point_err = fc.err;
    const auto& creeping = fc.creeping;
    const double tau_fit = fc.tau0, mu_fit = fc.mu;
    const std::size_t steps = fc.steps + cal.steps;
    const double dt = fc.dt;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    examples::json_object out;
    out.add("cell", "lees-edwards")
        .add("rates", o.rates)
        .add("strains", o.strains.empty() ? std::vector<double>(o.rates.size(), o.strain) : o.strains)
        .add("shear_rate", point_gd)
        .add("shear_stress", point_tau)
        .add("shear_stress_error", point_err)
        .add("rate_of_point", point_rate)
        .add("unyielded_rates", std::vector<double>{})
        .add("creeping_rates", creeping);
    add_bingham(out, {tau_fit, mu_fit, o.tau0, o.mu_p, o.compensate && !given, tau0_c, mu_c, F_tau, F_mu, f_tau, f_mu, st, m_reg});
    out.add("box", L)
        .add("time_step_safety", o.step_safety)
        .add("calibrated", o.calibrate)
        .add("contacts_given", given)
        .add("calibration_yield_factor", a)
        .add("calibration_viscosity_factor", b)
        .add("calibration_yield_stress", cal.tau0)
        .add("calibration_plastic_viscosity", cal.mu)
        .add("calibration_shear_stress", cal.tau)
        .add("calibration_runs", o.calibrate ? o.calibration_runs : 0)
        .add("calibration_contact_yield_stress", column_of(iterates, 0))
        .add("calibration_contact_plastic_viscosity", column_of(iterates, 1))
        .add("calibration_fit_yield_stress", column_of(iterates, 2))
        .add("calibration_fit_plastic_viscosity", column_of(iterates, 3))
        .add("particles", fc.particles)
        .add("steps", steps)
        .add("dt", dt)
        .add("seconds", seconds)
        .add("particle_steps_per_second", double(steps) * double(fc.particles) / seconds);
    std::cout << out.str() << "\n";
    return 0;
}

}  // namespace shear_box
}  // namespace
