// impact: one binary or wall impact (Chung & Ooi 2011 benchmark set-ups); prints one JSON object.
#include <iostream>

#include <wetdem/analysis/impact.hpp>
#include <wetdem/wetdem.hpp>

#include "../common/cli.hpp"

namespace {
const char* help = R"(usage: impact --vn V [options]          (all values SI)

Runs one impact of particle 1 (radius r1) against particle 2 (radius r2, at rest) or a plane wall
and prints one JSON object.

  --law hertz|linear    contact law (default hertz: Hertz-Mindlin; linear: spring-dashpot)
  --r1 R                radius of particle 1 (m, default 0.01)
  --r2 R|wall           radius of particle 2, or `wall` (default wall); a wall has the particle's
                        Young's modulus and Poisson ratio unless --wall-youngs/--wall-poisson
  --density RHO         particle density (kg/m^3, default 2500)
  --youngs E            Young's modulus (Pa, default 1e9)
  --poisson NU          Poisson ratio (default 0.3)
  --restitution E       normal coefficient of restitution, (0, 1], 1 = elastic (default 1)
  --friction MU         sliding friction coefficient (default 0)
  --rolling-friction M  rolling resistance coefficient (default 0)
  --vn V                normal approach speed (m/s, required)
  --vt V                tangential speed of particle 1's centre (m/s, default 0)
  --omega W             initial spin of particle 1 about the axis that couples with vt (rad/s)
  --dt DT               time step (s, default: analytic contact duration / 50)
  --precision P         double|float (default double)
  --integrator I        velocity_verlet|symplectic_euler (default velocity_verlet)
  --stiffness K         normal spring constant of the linear law (N/m; required with --law linear)
  --wall-youngs E       wall Young's modulus (Pa), e.g. 1000x the particle's for a rigid wall
  --wall-poisson NU     wall Poisson ratio
  --phase F             where in a time step the surfaces first touch, [0, 1) (default 0.5)
  --allow-unstable      accept a time step above the stability limit

Output keys: contact_duration (s), max_overlap (m), max_normal_force (N), restitution (normal),
rebound_vn (separation speed, m/s), rebound_vt (tangential velocity of particle 1's centre
relative to its partner, m/s), rebound_omega (spin of particle 1, rad/s), steps, dt (s).
)";

template <class Law, class Real>
wetdem::analysis::impact_result dispatch_integrator(const wetdem::analysis::impact_setup& s, const std::string& integ) {
    using namespace wetdem;
    if (integ == "symplectic_euler") return analysis::run_impact<Law, Real, integrate::symplectic_euler<>>(s);
    return analysis::run_impact<Law, Real, integrate::velocity_verlet<>>(s);
}
}  // namespace

int main(int argc, char** argv) {
    using namespace wetdem;
    examples::cli args(argc, argv, help,
                       {"law", "r1", "r2", "density", "youngs", "poisson", "restitution", "friction",
                        "rolling-friction", "vn", "vt", "omega", "dt", "precision", "integrator", "stiffness",
                        "wall-youngs", "wall-poisson", "phase"},
                       {"allow-unstable"});
    try {
        analysis::impact_setup s;
        const std::string law = args.text("law", "hertz");
        if (law != "hertz" && law != "linear") args.fail("--law must be hertz or linear");
        const std::string prec = args.text("precision", "double");
        if (prec != "double" && prec != "float") args.fail("--precision must be double or float");
        const std::string integ = args.text("integrator", "velocity_verlet");
        if (integ != "velocity_verlet" && integ != "symplectic_euler")
            args.fail("--integrator must be velocity_verlet or symplectic_euler");
        s.r1 = args.number("r1", 0.01);
        const std::string r2 = args.text("r2", "wall");
        if (r2 != "wall") s.r2 = args.number("r2");
        s.density = args.number("density", s.density);
        s.youngs = args.number("youngs", s.youngs);
        s.poisson = args.number("poisson", s.poisson);
        s.restitution = args.number("restitution", 1.0);
        s.friction = args.number("friction", 0.0);
        s.rolling_friction = args.number("rolling-friction", 0.0);
        if (!args.has("vn")) args.fail("--vn is required");
        s.vn = *args.number("vn");
        s.vt = args.number("vt", 0.0);
        s.omega = args.number("omega", 0.0);
        s.dt = args.number("dt");
        s.stiffness = args.number("stiffness");
        s.wall_youngs = args.number("wall-youngs");
        s.wall_poisson = args.number("wall-poisson");
        s.allow_unstable = args.has("allow-unstable");
        s.phase = args.number("phase", 0.5);
        if (law == "linear" && !s.stiffness) args.fail("--law linear needs --stiffness");

        analysis::impact_result r;
        using HM = contact::hertz_mindlin<contact::rolling::epsd>;
        using LS = contact::linear_spring_dashpot<contact::rolling::epsd>;
        if (law == "hertz") r = prec == "float" ? dispatch_integrator<HM, float>(s, integ) : dispatch_integrator<HM, double>(s, integ);
        else r = prec == "float" ? dispatch_integrator<LS, float>(s, integ) : dispatch_integrator<LS, double>(s, integ);

        examples::json_object j;
        j.add("contact_duration", r.contact_duration)
            .add("max_overlap", r.max_overlap)
            .add("max_normal_force", r.max_normal_force)
            .add("restitution", r.restitution)
            .add("rebound_vn", r.rebound_vn)
            .add("rebound_vt", r.rebound_vt)
            .add("rebound_omega", r.rebound_omega)
            .add("steps", r.steps)
            .add("dt", r.dt);
        std::cout << j.str() << std::endl;
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
}
