#include "apps/sweep/dir_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "kernels/errors.h"

namespace plensim::sweep {
namespace {

// A directory that cannot be locked is written unlocked rather than not at all.
void warn_unlocked(const std::string& dir, int error) {
    std::fprintf(stderr, "plensim: warning: %s: cannot lock the output directory (%s); a second command on it would not be refused\n",
                 dir.c_str(), std::strerror(error));
}

}  // namespace

DirectoryLock::DirectoryLock(const std::string& dir) {
    // O_CLOEXEC: a child that execs (plensim paper's rows, helper programs) does not keep it.
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0 && errno == EACCES) {   // writable but not readable (mode 0300)
        warn_unlocked(dir, errno);
        return;
    }
    if (fd_ < 0) throw InputError(located(dir, 0, std::string("cannot open the output directory: ") + std::strerror(errno)));
    int r;
    while ((r = ::flock(fd_, LOCK_EX | LOCK_NB)) < 0 && errno == EINTR) {
    }
    if (r == 0) return;
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
        throw InputError(located(dir, 0, "another plensim command is writing this directory; wait for it to end or use another --out"));
    // A file system without flock (ENOLCK, EOPNOTSUPP; NFS emulates it with a write lock, which a
    // directory's read-only descriptor cannot take: EBADF).
    warn_unlocked(dir, error);
}

std::optional<DirectoryLock> lock_if_directory(const std::string& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) return std::nullopt;
    return std::optional<DirectoryLock>(std::in_place, dir);
}

DirectoryLock::~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);   // closing the last descriptor of the open file releases the lock
}

}  // namespace plensim::sweep
