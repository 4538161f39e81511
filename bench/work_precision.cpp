// Work-precision of a single impact: error against the analytic answer versus cost, for several
// time steps, both integrators and both precisions.
//   contact duration: elastic Hertz impact (Chung & Ooi test 1, glass), analytic 2.943 d_max / v
//   restitution:      Hertz, requested e = 0.3, worst and mean over 8 contact phases
//   linear e:         linear spring-dashpot, requested e = 0.3, worst and mean over 8 phases
// Cost: steps per contact and measured wall time per impact. Prints a Markdown table.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <wetdem/analysis/impact.hpp>
#include <wetdem/wetdem.hpp>

using namespace wetdem;

namespace {
struct row {
    double duration_err, e_worst, e_mean, lin_worst, lin_mean, us_per_impact;
    std::size_t steps;
};

template <class Real, class Integ>
row measure(double n, const std::vector<double>& phases) {
    using HM = contact::hertz_mindlin<>;
    using LS = contact::linear_spring_dashpot<>;
    analysis::impact_setup s;
    s.r1 = s.r2.emplace(0.01);
    s.youngs = 4.8e10;
    s.poisson = 0.2;
    s.density = 2800;
    s.vn = 2.0;
    const auto p = analysis::pair_of(s);
    const auto a = analysis::hertz_elastic_impact(p.m_eff, p.r_eff, p.e_star, s.vn);
    row r{};
    s.dt = a.duration / n;
    (void)analysis::run_impact<HM, Real, Integ>(s);  // warm-up: first-touch page faults, caches
    const auto t0 = std::chrono::steady_clock::now();
    const auto el = analysis::run_impact<HM, Real, Integ>(s);
    r.us_per_impact = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    r.steps = el.steps;
    r.duration_err = std::abs(el.contact_duration / a.duration - 1);
    const double e = 0.3, k = 1e7;
    const double tl = M_PI * std::sqrt(p.m_eff / k);
    for (double ph : phases) {
        s.phase = ph;
        s.restitution = e;
        s.stiffness.reset();
        s.dt = a.duration / n;
        const double eh = analysis::run_impact<HM, Real, Integ>(s).restitution / e - 1;
        s.stiffness = k;
        s.dt = tl / n;
        const double elin = analysis::run_impact<LS, Real, Integ>(s).restitution / e - 1;
        r.e_worst = std::max(r.e_worst, std::abs(eh));
        r.lin_worst = std::max(r.lin_worst, std::abs(elin));
        r.e_mean += eh / double(phases.size());
        r.lin_mean += elin / double(phases.size());
    }
    r.e_mean = std::abs(r.e_mean);
    r.lin_mean = std::abs(r.lin_mean);
    return r;
}

template <class Real, class Integ>
void table(const char* label, const std::vector<double>& ns, const std::vector<double>& phases) {
    for (double n : ns) {
        const row r = measure<Real, Integ>(n, phases);
        std::printf("| %s | Tc/%g | %zu | %.1f | %.2e | %.2e | %.2e | %.2e | %.2e |\n", label, n, r.steps, r.us_per_impact,
                    r.duration_err, r.e_worst, r.e_mean, r.lin_worst, r.lin_mean);
    }
}
}  // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    const std::vector<double> ns = quick ? std::vector<double>{25, 100} : std::vector<double>{10, 25, 50, 100, 200, 400};
    std::vector<double> phases;
    for (int i = 0; i < (quick ? 2 : 8); ++i) phases.push_back(double(i) / (quick ? 2 : 8));
    std::printf("| integrator, precision | dt | steps | us/impact | duration error | e error (Hertz, worst) | "
                "e error (Hertz, mean) | e error (linear, worst) | e error (linear, mean) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    table<double, integrate::velocity_verlet<>>("velocity Verlet, double", ns, phases);
    table<float, integrate::velocity_verlet<>>("velocity Verlet, float", ns, phases);
    table<double, integrate::symplectic_euler<>>("symplectic Euler, double", ns, phases);
    table<float, integrate::symplectic_euler<>>("symplectic Euler, float", ns, phases);
    return 0;
}
