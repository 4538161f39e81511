// The threads of the parallel passes: a team of workers that wait by spinning, started once
// and reused by every pass, with a spin barrier. A pass and a barrier make no system call.
//
// Why not OpenMP regions: libgomp ends every region and every barrier with a futex call, also on
// one thread. On a kernel with page-table isolation and no PCID (this project's machine, and
// many VMs) each system call empties the TLB, so the pass after it walks the page tables again
// for every page it touches; on settle10k that cost each thread of a two-thread advance as much
// as the whole one-thread advance (docs/performance.md §3). The team's workers spin between
// passes (they sleep on a futex only after `spin_before_sleep` without work, so an idle
// program does not hold its cores), and the caller's thread is thread 0.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "../config.hpp"

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

#if !defined(WETDEM_SPIN_PAUSE)
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define WETDEM_SPIN_PAUSE() _mm_pause()
#elif defined(__aarch64__)
#define WETDEM_SPIN_PAUSE() asm volatile("yield")
#else
#define WETDEM_SPIN_PAUSE() ((void)0)
#endif
#endif

namespace wetdem {

/// One turn of a spin wait: a pause, and every 65 536 turns the core yielded (a waiter on a
/// core that also runs the thread it waits for: more threads than cores).
inline void spin_pause(std::uint32_t& spins) noexcept {
    WETDEM_SPIN_PAUSE();
    if ((++spins & 0xffffu) == 0) std::this_thread::yield();
}

class thread_team;
namespace detail {
/// The team whose pass this thread runs (null outside one).
inline thread_local thread_team* team_now = nullptr;

/// The processor this thread runs on (-1 where unknown).
inline int current_cpu() noexcept {
#if defined(__linux__)
    return sched_getcpu();
#else
    return -1;
#endif
}

/// Moves this thread off processor `cpu` and gives it back the processors it was allowed
/// (its affinity mask for a moment without `cpu`: the kernel moves it at once, and the
/// restored mask pins nothing). Nothing where it may run on `cpu` alone.
inline void move_off(int cpu) noexcept {
#if defined(__linux__)
    cpu_set_t all;
    if (cpu < 0 || cpu >= CPU_SETSIZE || pthread_getaffinity_np(pthread_self(), sizeof all, &all) != 0) return;
    if (CPU_COUNT(&all) < 2 || !CPU_ISSET(cpu, &all)) return;
    cpu_set_t other = all;
    CPU_CLR(cpu, &other);
    if (pthread_setaffinity_np(pthread_self(), sizeof other, &other) == 0)
        (void)pthread_setaffinity_np(pthread_self(), sizeof all, &all);
#else
    (void)cpu;
#endif
}
}  // namespace detail

/// How long a worker spins without work before it sleeps (waking it then costs the caller a
/// system call). Atomic: the workers read it while the program may set it.
inline std::atomic<std::chrono::microseconds> spin_before_sleep{std::chrono::microseconds(2000)};

class thread_team {
public:
    /// A team of k threads: the caller's and k - 1 workers.
    explicit thread_team(unsigned k) : size_(k < 1 ? 1 : k) {
        caller_cpu_.v.store(std::uint32_t(detail::current_cpu()), std::memory_order_relaxed);
        workers_.reserve(size_ - 1);
        for (unsigned id = 1; id < size_; ++id) workers_.emplace_back([this, id] { work(id); });
    }
    thread_team(const thread_team&) = delete;
    thread_team& operator=(const thread_team&) = delete;
    ~thread_team() {
        stop_.store(true, std::memory_order_relaxed);
        wake();
        for (auto& w : workers_) w.join();
    }

    unsigned size() const noexcept { return size_; }

    /// f(id, k) on every thread id in [0, k) of the team, the caller's as id 0; returns when all
    /// have. Inside a pass f runs here alone, as f(0, 1); a pass from another thread of the
    /// program waits for the one running. An exception from f is rethrown here (the first
    /// one; f must not throw before a barrier, or the others wait at it for ever).
    template <class F>
    void run(F&& f) {
        if (detail::team_size > 1 || size_ == 1) return f(0u, 1u);
        std::lock_guard<std::mutex> lock(use_);
        using Fn = std::remove_reference_t<F>;
        call_ = [](void* c, unsigned id, unsigned k) { (*static_cast<Fn*>(c))(id, k); };
        task_ = const_cast<void*>(static_cast<const void*>(&f));
        finished_.v.store(0, std::memory_order_relaxed);
        caller_cpu_.v.store(std::uint32_t(detail::current_cpu()), std::memory_order_relaxed);
        wake();
        enter(0);
        try {
            f(0u, size_);
        } catch (...) {
            keep(std::current_exception());
        }
        leave();
        // the workers' finishing writes happen-before this acquire
        for (std::uint32_t spins = 0; finished_.v.load(std::memory_order_acquire) != size_ - 1;) spin_pause(spins);
        if (error_) {
            auto e = error_;
            error_ = nullptr;
            std::rethrow_exception(e);
        }
    }

    /// Every thread of the pass waits here until all have arrived (an arrival counter and a
    /// generation; no system call unless a thread has spun a long time: then it yields its
    /// core, for a team with more threads than the machine has cores).
    void barrier() noexcept {
        if (detail::team_size <= 1) return;
        const std::uint32_t g = generation_.v.load(std::memory_order_acquire);
        if (arrived_.v.fetch_add(1, std::memory_order_acq_rel) + 1 == std::uint32_t(detail::team_size)) {
            arrived_.v.store(0, std::memory_order_relaxed);
            generation_.v.store(g + 1, std::memory_order_release);
            return;
        }
        for (std::uint32_t spins = 0; generation_.v.load(std::memory_order_acquire) == g;) spin_pause(spins);
    }

private:
    struct alignas(64) padded {
        std::atomic<std::uint32_t> v{0};
    };

    void enter(unsigned id) noexcept {
        detail::team_id = int(id);
        detail::team_size = int(size_);
        detail::team_now = this;
    }
    static void leave() noexcept {
        detail::team_id = 0;
        detail::team_size = 1;
        detail::team_now = nullptr;
    }
    void keep(std::exception_ptr e) {
        std::lock_guard<std::mutex> lock(error_lock_);
        if (!error_) error_ = e;
    }

    /// A new pass (or the stop) for the workers: sleepers are woken, spinners see the epoch.
    void wake() noexcept {
        epoch_.v.fetch_add(1, std::memory_order_seq_cst);
        if (sleepers_.v.load(std::memory_order_seq_cst) > 0) epoch_.v.notify_all();
    }

    /// A worker on the processor of the thread that made the team, or that starts the pass it
    /// is about to run, moves off it: the kernel starts a new thread, and wakes a sleeping one,
    /// on its waker's processor, and the two then spin in turn on one core, each wait lasting
    /// until a yield (2.8 ms), while the other core idles until the load balancer moves one
    /// (settle10k on two threads: the first 1 000 steps 0.062-0.19 s against 0.063-0.084 s with
    /// the move). The caller's processor is read when it is fresh (the caller records it just
    /// before it starts the pass): a check in the idle spin between passes could find a stale
    /// one and send the worker onto the caller's new processor.
    void leave_caller_cpu() const noexcept {
        const int mine = detail::current_cpu();
        if (mine >= 0 && std::uint32_t(mine) == caller_cpu_.v.load(std::memory_order_relaxed)) detail::move_off(mine);
    }

    void work(unsigned id) {
        std::uint32_t seen = 0;
        leave_caller_cpu();
        for (;;) {
            std::uint32_t e;
            auto since = std::chrono::steady_clock::now();
            for (std::uint32_t spins = 0; (e = epoch_.v.load(std::memory_order_acquire)) == seen;) {
                WETDEM_SPIN_PAUSE();
                if ((++spins & 0x3ffu) != 0) continue;
                if (std::chrono::steady_clock::now() - since < spin_before_sleep.load(std::memory_order_relaxed)) continue;
                sleepers_.v.fetch_add(1, std::memory_order_seq_cst);
                epoch_.v.wait(seen, std::memory_order_seq_cst);  // returns at once if the epoch moved
                sleepers_.v.fetch_sub(1, std::memory_order_relaxed);
                since = std::chrono::steady_clock::now();
            }
            seen = e;
            if (stop_.load(std::memory_order_relaxed)) return;
            leave_caller_cpu();  // (the epoch's acquire makes the caller's processor visible)
            enter(id);
            try {
                call_(task_, id, size_);
            } catch (...) {
                keep(std::current_exception());
            }
            leave();
            finished_.v.fetch_add(1, std::memory_order_release);
        }
    }

    const unsigned size_;
    std::vector<std::thread> workers_;
    std::mutex use_, error_lock_;
    void (*call_)(void*, unsigned, unsigned) = nullptr;
    void* task_ = nullptr;
    std::exception_ptr error_;
    std::atomic<bool> stop_{false};
    padded epoch_, sleepers_, finished_, arrived_, generation_;
    padded caller_cpu_;  ///< the processor of the thread that made the team or last started a pass
};

/// The team of k threads the passes share (made again when k changes; a program that changes
/// the thread count while another of its threads runs a pass must not). A child process made
/// by fork() has none of its parent's workers: it must not run threaded passes on a team its
/// parent started (exec, or set_threads(1) in the child).
inline thread_team& team_of(unsigned k) {
    static std::mutex guard;
    static std::unique_ptr<thread_team> team;
    std::lock_guard<std::mutex> lock(guard);
    if (!team || team->size() != k) {
        team.reset();
        team = std::make_unique<thread_team>(k);
    }
    return *team;
}

/// f(id, k) on the threads (max_threads() of them), the caller's as id 0.
template <class F>
inline void parallel_region(F&& f) {
    team_of(unsigned(max_threads())).run(f);
}

/// The barrier of the pass this thread runs in (nothing outside one).
inline void team_barrier() noexcept {
    if (detail::team_now) detail::team_now->barrier();
}

}  // namespace wetdem
