#include "apps/sweep/runner.h"

#include <thread>
#include <chrono>

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "apps/runtime/interrupt_cleanup.h"
#include "kernels/errors.h"
#include "kernels/image_io.h"

extern char** environ;

namespace plensim::sweep {

std::string self_exe() {
    std::error_code ec;
    const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("/proc/self/exe") : p.string();
}

namespace {

// In a freshly forked child: die with the sweep, no standard input, stdout and stderr to the files.
// SIGTERM, not SIGKILL: the point's own handler removes its partial files, and a point renaming its
// files into place finishes that first (kernels/image_io.h SignalsHeld), so no point directory is
// left half replaced or with staged files beside a report a resume would take as done.
void become_point(pid_t parent, const std::string& stdout_path, const std::string& stderr_path) {
    // A SIGTERM the sweep was started with ignored would keep the point running as an orphan,
    // holding its point directory's lock against the resume: the point takes the default action.
    struct sigaction term {};
    if (::sigaction(SIGTERM, nullptr, &term) == 0 && term.sa_handler == SIG_IGN) ::signal(SIGTERM, SIG_DFL);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || err < 0) ::_exit(126);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
}

// fork() for a sweep point: in the child (return 0) the point is already set up. The signals the
// interrupt clean-up handles are blocked across fork() until the child has forgotten the sweep's
// registered paths: a SIGTERM sent to a point just forked (a sweep ending on an error) would
// otherwise run the inherited handler over the sweep's staged files and directories.
pid_t fork_point(const std::string& stdout_path, const std::string& stderr_path) {
    const pid_t parent = ::getpid();
    std::fflush(nullptr);
    const sigset_t cleanup_signals = runtime::interrupt_cleanup_signals();
    sigset_t before;
    ::pthread_sigmask(SIG_BLOCK, &cleanup_signals, &before);
    const pid_t pid = ::fork();
    if (pid == 0) {
        runtime::forget_inherited_cleanup();   // the sweep's registered paths stay the sweep's
        ::sigprocmask(SIG_SETMASK, &before, nullptr);   // a signal held meanwhile ends the point now
        become_point(parent, stdout_path, stderr_path);
        return 0;
    }
    const int fork_error = errno;
    ::pthread_sigmask(SIG_SETMASK, &before, nullptr);
    if (pid < 0) throw InputError(std::string("cannot fork a sweep point: ") + std::strerror(fork_error));
    return pid;
}

}  // namespace

Child::Child(const std::string& exe, const std::vector<std::string>& args, const std::string& stdout_path,
             const std::string& stderr_path)
    : start_(std::chrono::steady_clock::now()) {
    // Everything the child needs is built before fork: after it only async-signal-safe calls.
    std::vector<std::string> argv_s{exe};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : argv_s) argv.push_back(s.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=", 34) != 0) env_s.emplace_back(*e);
    env_s.emplace_back("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1");
    std::vector<char*> envp;
    for (std::string& s : env_s) envp.push_back(s.data());
    envp.push_back(nullptr);
    pid_ = fork_point(stdout_path, stderr_path);
    if (pid_ == 0) {
        ::execve(argv[0], argv.data(), envp.data());
        const char msg[] = "plensim sweep: cannot exec the plensim executable\n";
        (void)!::write(2, msg, sizeof msg - 1);
        ::_exit(127);
    }
}

Child::Child(const std::function<int()>& job, const std::string& stdout_path, const std::string& stderr_path)
    : start_(std::chrono::steady_clock::now()) {
    pid_ = fork_point(stdout_path, stderr_path);
    if (pid_ == 0) {
        ::setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
        const int status = job();
        std::fflush(nullptr);
        ::_exit(status);
    }
}

Child::Child(Child&& o) noexcept
    : pid_(o.pid_), status_(o.status_), signalled_(o.signalled_), start_(o.start_) {
    o.pid_ = -1;
}

void Child::ask_to_end() const {
    if (pid_ > 0) ::kill(pid_, SIGTERM);
}

Child::~Child() {
    if (pid_ <= 0) return;
    // A sweep stopped by an error ends its running points as PR_SET_PDEATHSIG would: SIGTERM lets a
    // point remove its partial files (and finish a rename it has begun); SIGKILL only if it hangs.
    ask_to_end();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (!poll() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (pid_ > 0) kill();
}

bool Child::poll() {
    if (pid_ <= 0) return true;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == 0) return false;
    if (r < 0 && errno == EINTR) return false;
    pid_ = -1;
    if (r > 0 && WIFEXITED(st)) status_ = WEXITSTATUS(st);
    else if (r > 0 && WIFSIGNALED(st)) status_ = 128 + WTERMSIG(st), signalled_ = true;
    return true;
}

void Child::kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    status_ = 128 + SIGKILL;
    signalled_ = true;
    pid_ = -1;
}

double Child::elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::size_t remove_partial_outputs(pid_t pid, const std::vector<std::string>& dirs) {
    std::size_t removed = 0;
    for (const std::string& dir : dirs) {
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
            // `<name>.partial.<pid>` or, for a VCD SystemC names itself, `<name>.partial.<pid>.vcd`.
            if (partial_output_owner(entry.path().filename().string()) != pid) continue;
            std::error_code rm;
            if (std::filesystem::remove(entry.path(), rm)) ++removed;
        }
    }
    return removed;
}

std::string last_line(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line, last;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
        if (!line.empty()) last = line;
    }
    return last;
}

Progress::Progress(std::size_t total, std::size_t already_done, bool tty)
    : total_(total), done_(already_done), started_done_(already_done), tty_(tty),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

std::string Progress::line() const {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::size_t here = done_ - started_done_;
    const double rate = el > 0 && here ? static_cast<double>(here) / el : 0.0;
    char buf[200];
    std::string eta = "--";
    if (rate > 0) {
        const double s = static_cast<double>(total_ - done_) / rate;
        char e[64];
        if (s >= 3600) std::snprintf(e, sizeof e, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
        else if (s >= 60) std::snprintf(e, sizeof e, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
        else std::snprintf(e, sizeof e, "%.0fs", s);
        eta = e;
    }
    std::snprintf(buf, sizeof buf, "sweep: %zu/%zu done, %.2f points/s, ETA %s", done_, total_, rate, eta.c_str());
    return buf;
}

void Progress::point_done(const std::string& what) {
    ++done_;
    if (tty_) {
        last_draw_ = {};
        tick();
    } else {
        std::fprintf(stderr, "%s (%s)\n", line().c_str(), what.c_str());
    }
}

void Progress::tick() {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ < std::chrono::milliseconds(250)) return;
    last_draw_ = now;
    std::fprintf(stderr, "\r%s\033[K", line().c_str());
    std::fflush(stderr);
}

void Progress::note(const std::string& text) {
    if (tty_) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "%s\n", text.c_str());
    if (tty_) {
        last_draw_ = {};
        tick();
    }
}

void Progress::finish() {
    if (tty_) {
        last_draw_ = {};
        tick();
        std::fputc('\n', stderr);
    }
}

}  // namespace plensim::sweep
