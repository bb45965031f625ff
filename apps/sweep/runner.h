#pragma once
// Child processes of a sweep (fork + exec, one `plensim run` per point) and the progress line.
#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace plensim::sweep {

// The running executable (/proc/self/exe resolved).
std::string self_exe();

class Child {
public:
    // Starts `exe args...` with stdout and stderr redirected to the files, the environment plus
    // SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=1. The child dies with the sweep (PR_SET_PDEATHSIG, SIGTERM).
    // InputError when fork fails.
    Child(const std::string& exe, const std::vector<std::string>& args, const std::string& stdout_path,
          const std::string& stderr_path);
    // Forks without exec and runs `job` in the child, whose return value is the exit status: the
    // child inherits the loaded libraries, so no dynamic linking per point. The parent must not
    // have elaborated a SystemC design (the child elaborates its own).
    Child(const std::function<int()>& job, const std::string& stdout_path, const std::string& stderr_path);
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    Child(Child&& o) noexcept;
    Child& operator=(Child&&) = delete;
    ~Child();  // ends and reaps a child still running: SIGTERM, so it removes its partial files, then SIGKILL after 2 s

    // True once the child has ended (reaped); never blocks.
    bool poll();
    // SIGKILL and reap.
    void kill();
    // SIGTERM without waiting: a caller ending several children asks them all first, so that their
    // destructors' waits overlap instead of adding up.
    void ask_to_end() const;
    // The child's process id while it runs, -1 once reaped.
    pid_t pid() const { return pid_; }
    double elapsed_s() const;
    // After poll() returned true: exit status, or 128 + signal.
    int status() const { return status_; }
    bool signalled() const { return signalled_; }

private:
    pid_t pid_ = -1;
    int status_ = -1;
    bool signalled_ = false;
    std::chrono::steady_clock::time_point start_;
};

// A scope's guard over the children it runs, declared after their container: left by an error, it
// asks every child to end before the container's Child destructors wait for them one by one, so
// their grace periods overlap. `child_of(element)` gives an element's Child, or nullptr.
template <class Children, class ChildOf>
struct AskAllToEndOnExit {
    const Children& children;
    ChildOf child_of;
    ~AskAllToEndOnExit() {
        for (const auto& element : children)
            if (const Child* child = child_of(element)) child->ask_to_end();
    }
};

// Removes the files a killed child left half-written in `dirs` (not their subdirectories): its
// outputs are staged as `<name>.partial.<pid>` (kernels/image_io.h), and SIGKILL gives it no
// chance to remove them. Returns how many were removed.
std::size_t remove_partial_outputs(pid_t pid, const std::vector<std::string>& dirs);

// The last non-empty line of a file (trimmed), "" when there is none.
std::string last_line(const std::string& path);

// done/total, rate and ETA: `\r` updates on a terminal, one plain line per point otherwise.
class Progress {
public:
    Progress(std::size_t total, std::size_t already_done, bool tty);
    // A point finished: `what` is e.g. "0123abcd ok".
    void point_done(const std::string& what);
    // Redraws the terminal line (call now and then while waiting); no-op when not a terminal.
    void tick();
    // A line of its own on stderr ("sweep: ..."), above the terminal's progress line, which is redrawn.
    void note(const std::string& text);
    void finish();

private:
    std::string line() const;
    std::size_t total_, done_, started_done_;
    bool tty_;
    std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace plensim::sweep
