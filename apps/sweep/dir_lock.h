#pragma once
// An exclusive lock on an output directory while a command writes it (run, depth, render, sweep,
// merge, paper), so that two commands given the same --out cannot interleave their files or rows (flock(2) on the directory itself:
// no lock file is left behind, and the kernel drops the lock when the holder dies, kill -9 too).

#include <optional>
#include <string>

namespace plensim::sweep {

class DirectoryLock {
public:
    // Locks the existing directory `dir`, without waiting. InputError naming `dir` when another
    // process holds it or it cannot be opened; on a file system that cannot lock, a warning on
    // stderr and no lock.
    explicit DirectoryLock(const std::string& dir);
    ~DirectoryLock();
    DirectoryLock(const DirectoryLock&) = delete;
    DirectoryLock& operator=(const DirectoryLock&) = delete;

    // The descriptor holding the lock. A child forked without exec shares the lock through it, so
    // a point's child closes its copy: the lock then ends with the sweep, not with its last child.
    int fd() const { return fd_; }   // -1 without a lock

private:
    int fd_ = -1;
};

// The lock of `dir` if it is a directory already, none otherwise (a command that makes the
// directory locks it after making it).
std::optional<DirectoryLock> lock_if_directory(const std::string& dir);

}  // namespace plensim::sweep
