// SystemC elaborates and runs one simulation per process: the bench programs run each
// measurement in a forked child and read its result back through a pipe.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace plensim::bench {

// Runs `job` in a child process and returns what it returned (empty if the child died).
template <typename Job>
std::string in_child(Job job) {
    int fd[2];
    if (pipe(fd) != 0) std::exit(1);
    const pid_t pid = fork();
    if (pid == 0) {
        close(fd[0]);
        const std::string out = job();
        if (write(fd[1], out.data(), out.size()) < 0) _exit(1);
        _exit(0);
    }
    close(fd[1]);
    std::string out;
    char buf[256];
    ssize_t n;
    while ((n = read(fd[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    return out;
}

}  // namespace plensim::bench
