// settle: the peers' reference scene (../shared/peers/in.settle.lmp). Monodisperse spheres
// settle under gravity in a closed box; Hertz-Mindlin, six walls of the same material.
#include <chrono>
#include <iostream>
#include <string>

#include <wetdem/wetdem.hpp>

#include "../common/cli.hpp"
#include "../common/phases.hpp"
#include "../common/threads.hpp"

namespace {
const char* help = R"(usage: settle --data FILE [options]

Runs the settle scene of ../shared/peers from a LAMMPS atom_style sphere data file (as written by
gen_packing.py box N FILE) and prints one JSON object.

  --data FILE          packing; the box bounds in its header are the six walls
  --steps N            time steps (default 15000)
  --threads T          threads of the parallel passes (default 1)
  --balance B          fixed|measured: the threads' split of the contact passes (default fixed:
                       by the work estimate, runs repeat bit for bit; measured: follows each
                       thread's measured speed, for cores of unequal speed; thread_balance)
  --precision P        double|float (default double)
  --vtu DIR            write the end state as DIR/settle_000000.vtu (+ .pvd)
  --sort-interval K    reorder particles spatially every K list builds (default 10, 0 = never)
  --skin S             Verlet skin (m, default 2e-4 as in.settle.lmp; a performance knob only:
                       the contacts and the results do not depend on it)

Physics (fixed, as in.settle.lmp): E = 1e7 Pa, nu = 0.3, e = 0.5, mu = 0.5 for particles and walls,
gravity 9.81 m/s^2 along -z, dt = 5e-6 s, Verlet skin 0.2 mm.

Output keys: particles, steps, loop_seconds (time-stepping loop only), particle_steps_per_second,
kinetic_energy (translational, J, at the end), mean_contacts (particle-particle contacts per
particle at the end, as LAMMPS' contact/atom), rebuilds (neighbour-list builds), threads,
list_entries_per_particle, precision, time_shares (fractions of the loop: integrate,
neighbours, contacts, meshes, bridges, transfer), contact_thread_balance (with threads: the
contact passes' mean working time of a thread over the slowest's; 1 on one thread), balance,
thread_shares (each thread's share of the contact passes' work at the end).
)";

template <class Real>
int run(const wetdem::io::lammps_data& data, long steps, int threads, const std::string& vtu, long sort,
        double skin, wetdem::thread_balance balance) {
    using namespace wetdem;
    namespace u = wetdem::units;
    using scene_t = scene<precision<Real>, contact::hertz_mindlin<>, integrate::velocity_verlet<>,
                          neighbour::verlet_list<>>;
    scene_t s;
    const double rho = data.atoms.empty() ? 2500.0 : data.atoms.front().density;
    const auto m = s.add_material({rho * u::kilograms_per_cubic_metre, 1.0e7 * u::pascals, 0.3, "glass"});
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    for (const auto& a : data.atoms)
        s.add_particle({u::xyz(a.x[0], a.x[1], a.x[2]) * u::metres, 0.5 * a.diameter * u::metres, m,
                        u::xyz(a.v[0], a.v[1], a.v[2]) * u::metres_per_second});
    const char* names[3][2] = {{"x-low", "x-high"}, {"y-low", "y-high"}, {"z-low", "z-high"}};
    for (int d = 0; d < 3; ++d) {
        u::xyz n(d == 0, d == 1, d == 2);
        u::xyz p_lo(0, 0, 0), p_hi(0, 0, 0);
        (&p_lo.x)[d] = data.lo[std::size_t(d)];
        (&p_hi.x)[d] = data.hi[std::size_t(d)];
        s.add_wall(geometry::plane{p_lo * u::metres, n}, m, {}, names[d][0]);
        s.add_wall(geometry::plane{p_hi * u::metres, u::xyz(-n.x, -n.y, -n.z)}, m, {}, names[d][1]);
    }
    s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
    s.set_time_step(5.0e-6 * u::seconds);
    s.neighbour_search().set_skin(skin * u::metres);
    s.set_sort_interval(std::size_t(sort));
    s.set_thread_balance(balance);
    set_threads(threads);
    s.prepare();
    const auto t0 = std::chrono::steady_clock::now();
    s.run(std::size_t(steps));
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!vtu.empty()) io::pvd_series(vtu, "settle").write(s.particles(), s.time());
    examples::json_object j;
    j.add("particles", s.size())
        .add("steps", std::size_t(steps))
        .add("loop_seconds", secs)
        .add("particle_steps_per_second", double(s.size()) * double(steps) / secs)
        .add("kinetic_energy", s.kinetic_energy().value())
        .add("mean_contacts", s.mean_contacts())
        .add("rebuilds", s.rebuilds())
        .add("list_entries_per_particle", double(s.pairs().size()) / double(s.size()))
        .add("threads", max_threads())
        .add("precision", std::string(sizeof(Real) == 4 ? "float" : "double"))
        .add_raw("time_shares", examples::time_shares(s.phase_seconds(), secs))
        .add("contact_thread_balance", s.phase_seconds().contact_balance())
        .add("balance", examples::balance_name(balance))
        .add_raw("thread_shares", examples::thread_shares(s.thread_shares()));
    std::cout << j.str() << std::endl;
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    wetdem::examples::cli args(argc, argv, help, {"data", "steps", "threads", "precision", "vtu", "sort-interval", "skin", "balance"});
    try {
        if (!args.has("data")) args.fail("--data is required");
        const auto data = wetdem::io::read_lammps_data(*args.text("data"));
        const long steps = args.integer("steps", 15000);
        const int threads = int(args.integer("threads", 1));
        if (steps < 0) args.fail("--steps must be >= 0");
        if (threads < 1) args.fail("--threads must be >= 1");
        const std::string prec = args.text("precision", "double");
        const long sort = args.integer("sort-interval", 10);
        if (sort < 0) args.fail("--sort-interval must be >= 0");
        const double skin = args.number("skin", 2e-4);
        const auto balance = wetdem::examples::balance_option(args);
        if (prec == "float") return run<float>(data, steps, threads, args.text("vtu", ""), sort, skin, balance);
        if (prec != "double") args.fail("--precision must be double or float");
        return run<double>(data, steps, threads, args.text("vtu", ""), sort, skin, balance);
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
}
