#pragma once
// What a command leaves behind when SIGINT, SIGTERM, SIGHUP or SIGXFSZ (a write past the file size
// limit) ends it: nothing it started. A signal the process inherited as ignored stays ignored. Its
// partial output files (a trace streamed while the simulation runs) are removed, the directories
// it created are removed if still empty, and then the signal takes its default action, so the
// exit status still says which signal ended the process.
//
// A signal handler can read nothing but process-wide state, so the paths live in one fixed table
// (with the flag that lets only the first handler clean up, the process's only globals; written by
// the main thread, read by the handler with unlink(2) and rmdir(2), which are async-signal-safe).
#include <signal.h>

#include <cstddef>
#include <string>

namespace plensim::runtime {

// Call once in main(): installs the handler for SIGINT, SIGTERM, SIGHUP and SIGXFSZ (those not ignored).
void install_interrupt_cleanup();

// The signals the handler takes (SIGINT, SIGTERM, SIGHUP, SIGXFSZ), for blocking them where the
// table must not be read half-way (across a fork, until the child has forgotten it).
sigset_t interrupt_cleanup_signals();

// In a freshly forked child: the paths the parent registered are the parent's to remove, not the
// child's (a sweep point ended by SIGTERM must not rmdir the sweep's own directories). Only
// async-signal-safe work, so it may be called between fork() and exec.
void forget_inherited_cleanup();

// While alive, `path` is removed if a signal ends the process: a file is unlinked, a directory
// removed only when empty. An empty path registers nothing. When the table is full (64 paths) the
// path is not registered (the command still works; only an interruption would leave it).
class RemovedOnInterrupt {
public:
    enum class Kind { file, empty_directory };
    RemovedOnInterrupt(const std::string& path, Kind kind);
    ~RemovedOnInterrupt();
    RemovedOnInterrupt(const RemovedOnInterrupt&) = delete;
    RemovedOnInterrupt& operator=(const RemovedOnInterrupt&) = delete;

private:
    int slot_ = -1;
};

}  // namespace plensim::runtime
