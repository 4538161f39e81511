// drum: a rotating drum of dry spheres (cylinder wall + two end caps turning about the axis).
// Demo mode writes a ParaView series and the drive torque; --data runs the peers' drum10k scene
// (../shared/peers/in.drum.lmp) from a settled bed and prints one JSON object.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include <wetdem/wetdem.hpp>

#include "../common/cli.hpp"
#include "../common/phases.hpp"
#include "../common/threads.hpp"

namespace {
const char* help = R"(usage: drum [options]

Demo (default): fills the lower part of a drum with spheres, lets them settle, turns the drum
and writes  OUT/drum.pvd (+ OUT/drum_*.vtu)  and  OUT/torque.csv  (time, drive torque, power).
  --out DIR            output folder (default drum-output)
  --particle-radius R  sphere radius (m, default 0.002)
  --fill F             filled fraction of the drum height (default 0.4)
  --time T             rotation time after settling (s, default 2.0)
  --settle T           settling time before the drum turns (s, default 0.3)
  --frames N           VTU frames over the run (default 40)

Peer scene (drum10k, same physics as in.drum.lmp):
  --data FILE          settled bed (LAMMPS data file); the drum axis is y through the origin
  --drum-radius R      (m, default: box x-high minus the 2 mm margin gen_packing.py adds)
  --ylo Y --yhi Y      end caps (m, default: box y-bounds minus/plus the same margin)
  --steps N            time steps (default 20000)
  --threads T          threads of the parallel passes (default 1)
  --balance B          fixed|measured: the threads' split of the contact passes (default fixed;
                       measured follows each thread's measured speed: thread_balance)
  --stl FILE           the drum as a triangle mesh (../shared/peers/gen_drum_stl.py, as LIGGGHTS
                       runs it) instead of the analytic cylinder and caps

Common: --period P (rotation period, s, default 3.0), --dt DT (default 5e-6 with --data, else
0.05 Rayleigh times), --precision double|float.
Physics: E = 1e7 Pa, nu = 0.3, e = 0.5, mu = 0.5, density 2500 kg/m^3, gravity -z.

JSON keys with --data: particles, steps, loop_seconds, particle_steps_per_second,
kinetic_energy (J), mean_contacts, drive_torque (N m about +y at the end), rebuilds, threads,
walls ("analytic" or "mesh"), time_shares (fractions of the loop: integrate, neighbours,
contacts, meshes), contact_thread_balance (with threads: the contact passes' mean working time
of a thread over the slowest's; 1 on one thread), balance, thread_shares (each thread's share of
the contact passes' work at the end).
)";

struct setup {
    double drum_radius = 0.04, ylo = -0.015, yhi = 0.015, period = 3.0;
};

template <class Scene>
std::array<wetdem::wall_id, 3> add_drum(Scene& s, wetdem::material_id m, const setup& d, bool turning) {
    using namespace wetdem;
    namespace u = wetdem::units;
    geometry::rigid_motion spin;
    if (turning) spin.angular_velocity = u::xyz(0, 2 * M_PI / d.period, 0) * u::radians_per_second;
    const auto shell = s.add_wall(geometry::cylinder{u::xyz(0, 0, 0) * u::metres, u::xyz(0, 1, 0),
                                                     d.drum_radius * u::metres, geometry::cylinder::side::inside},
                                  m, spin, "shell");
    const auto cap0 = s.add_wall(geometry::plane{u::xyz(0, d.ylo, 0) * u::metres, u::xyz(0, 1, 0)}, m, spin, "cap-low");
    const auto cap1 = s.add_wall(geometry::plane{u::xyz(0, d.yhi, 0) * u::metres, u::xyz(0, -1, 0)}, m, spin, "cap-high");
    return {shell, cap0, cap1};
}

template <class Scene, class Walls>
double drive_torque(const Scene& s, const Walls& w) {
    double t = 0;
    for (auto id : w) t -= s.wall_torque(id).y().value();  // torque the drive must supply
    return t;
}

template <class Real>
using drum_scene = wetdem::scene<wetdem::precision<Real>, wetdem::contact::hertz_mindlin<>,
                                 wetdem::integrate::velocity_verlet<>, wetdem::neighbour::verlet_list<>>;

template <class Real>
int run_peer(const wetdem::io::lammps_data& data, setup d, long steps, int threads, std::optional<double> dt,
             const std::string& stl, wetdem::thread_balance balance) {
    using namespace wetdem;
    namespace u = wetdem::units;
    drum_scene<Real> s;
    const double rho = data.atoms.empty() ? 2500.0 : data.atoms.front().density;
    const auto m = s.add_material({rho * u::kilograms_per_cubic_metre, 1.0e7 * u::pascals, 0.3, "glass"});
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    for (const auto& a : data.atoms)
        s.add_particle({u::xyz(a.x[0], a.x[1], a.x[2]) * u::metres, 0.5 * a.diameter * u::metres, m,
                        u::xyz(a.v[0], a.v[1], a.v[2]) * u::metres_per_second,
                        u::xyz(a.omega[0], a.omega[1], a.omega[2]) * u::radians_per_second});
    std::vector<wall_id> walls;
    if (stl.empty()) {
        for (auto w : add_drum(s, m, d, true)) walls.push_back(w);
    } else {
        geometry::rigid_motion spin;
        spin.angular_velocity = u::xyz(0, 2 * M_PI / d.period, 0) * u::radians_per_second;
        walls.push_back(s.add_wall(geometry::read_stl(stl), m, spin, "drum mesh"));
    }
    s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
    s.set_time_step(dt.value_or(5.0e-6) * u::seconds);
    s.neighbour_search().set_skin(0.2e-3 * u::metres);
    s.set_thread_balance(balance);
    set_threads(threads);
    s.prepare();
    s.reset_phase_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    s.run(std::size_t(steps));
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    wetdem::examples::json_object j;
    j.add("particles", s.size())
        .add("steps", std::size_t(steps))
        .add("loop_seconds", secs)
        .add("particle_steps_per_second", double(s.size()) * double(steps) / secs)
        .add("kinetic_energy", s.kinetic_energy().value())
        .add("mean_contacts", s.mean_contacts())
        .add("drive_torque", drive_torque(s, walls))
        .add("rebuilds", s.rebuilds())
        .add("list_entries_per_particle", double(s.pairs().size()) / double(s.size()))
        .add("threads", max_threads())
        .add("walls", stl.empty() ? "analytic" : "mesh")
        .add_raw("time_shares", wetdem::examples::time_shares(s.phase_seconds(), secs))
        .add("contact_thread_balance", s.phase_seconds().contact_balance())
        .add("balance", wetdem::examples::balance_name(balance))
        .add_raw("thread_shares", wetdem::examples::thread_shares(s.thread_shares()));
    std::cout << j.str() << std::endl;
    return 0;
}

template <class Real>
int run_demo(const wetdem::examples::cli& args) {
    using namespace wetdem;
    namespace u = wetdem::units;
    setup d;
    d.period = args.number("period", 3.0);
    const double r = args.number("particle-radius", 0.002);
    const double fill = args.number("fill", 0.4);
    const double t_rot = args.number("time", 2.0), t_settle = args.number("settle", 0.3);
    const long frames = args.integer("frames", 40);
    const std::filesystem::path out = args.text("out", "drum-output");
    std::filesystem::create_directories(out);

    drum_scene<Real> s;
    const material glass{2500.0 * u::kilograms_per_cubic_metre, 1.0e7 * u::pascals, 0.3, "glass"};
    const auto m = s.add_material(glass);
    s.set_default_interaction({.restitution = 0.5, .friction = 0.5});
    // a loose lattice in the lower part of the drum, jittered so that it collapses naturally
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.05 * r, 0.05 * r);
    const double a = 2.3 * r, zmax = -d.drum_radius + fill * 2 * d.drum_radius;
    for (double z = -d.drum_radius + a; z < zmax; z += a)
        for (double x = -d.drum_radius + a; x < d.drum_radius - a; x += a)
            for (double y = d.ylo + a; y < d.yhi - 0.5 * a; y += a)
                if (x * x + z * z < (d.drum_radius - 1.2 * r) * (d.drum_radius - 1.2 * r))
                    s.add_particle({u::xyz(x + jitter(rng), y + jitter(rng), z + jitter(rng)) * u::metres, r * u::metres, m});
    const auto walls = add_drum(s, m, d, false);
    s.set_gravity(u::xyz(0, 0, -9.81) * u::metres_per_second_squared);
    const double dt = args.number("dt", 0.05 * contact::normal::rayleigh_time_step(r, validate(glass)));
    s.set_time_step(dt * u::seconds);
    std::cout << "drum demo: " << s.size() << " spheres of radius " << r << " m, dt = " << dt << " s\n";

    s.run(std::size_t(t_settle / dt));
    geometry::rigid_motion spin;
    spin.angular_velocity = u::xyz(0, 2 * M_PI / d.period, 0) * u::radians_per_second;
    for (auto w : walls) s.set_wall_motion(w, spin);

    io::pvd_series series(out, "drum");
    io::csv_series torque(out / "torque.csv", {"time_s", "drive_torque_Nm", "power_W", "kinetic_energy_J"});
    const std::size_t steps = std::size_t(t_rot / dt), every = std::max<std::size_t>(1, steps / std::size_t(frames));
    const std::size_t sample = std::max<std::size_t>(1, steps / 400);
    series.write(s.particles(), s.time());
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 1; k <= steps; ++k) {
        s.step();
        if (k % sample == 0) {
            double p = 0;
            for (auto w : walls) p += s.wall_power(w).value();
            torque.row({s.time(), drive_torque(s, walls), p, s.kinetic_energy().value()});
        }
        if (k % every == 0) series.write(s.particles(), s.time());
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "turned " << t_rot << " s in " << secs << " s wall clock ("
              << double(s.size()) * double(steps) / secs << " particle-steps/s)\n"
              << "ParaView series: " << std::filesystem::absolute(series.collection()).string() << "\n"
              << "drive torque:    " << std::filesystem::absolute(torque.path()).string() << "\n";
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    wetdem::examples::cli args(argc, argv, help,
                               {"out", "particle-radius", "fill", "time", "settle", "frames", "data", "drum-radius",
                                "ylo", "yhi", "steps", "threads", "period", "dt", "precision", "stl", "balance"});
    try {
        const bool single = args.text("precision", "double") == "float";
        if (!args.has("data")) return single ? run_demo<float>(args) : run_demo<double>(args);
        const auto data = wetdem::io::read_lammps_data(*args.text("data"));
        setup d;
        const double margin = 0.002;  // gen_packing.py: box = drum bounds +/- 2 mm
        d.drum_radius = args.number("drum-radius", data.hi[0] - margin);
        d.ylo = args.number("ylo", data.lo[1] + margin);
        d.yhi = args.number("yhi", data.hi[1] - margin);
        d.period = args.number("period", 3.0);
        const long steps = args.integer("steps", 20000);
        const int threads = int(args.integer("threads", 1));
        const std::string stl = args.text("stl", "");
        const auto balance = wetdem::examples::balance_option(args);
        return single ? run_peer<float>(data, d, steps, threads, args.number("dt"), stl, balance)
                      : run_peer<double>(data, d, steps, threads, args.number("dt"), stl, balance);
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        return 1;
    }
}
