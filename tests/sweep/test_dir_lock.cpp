// apps/sweep/dir_lock.h: one writer per sweep output directory.
#include <catch2/catch.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "apps/sweep/dir_lock.h"
#include "kernels/errors.h"
#include "tests/support/temp_dir.h"

using namespace plensim;

TEST_CASE("dir lock: a second lock on a locked directory is refused naming the directory", "[sweep][lock]") {
    const test::TempDir d("lock_twice", "plensim_sweep_");
    const sweep::DirectoryLock first(d.path.string());
    // flock(2) locks conflict between two open()s even within one process, as between two sweeps.
    CHECK_THROWS_MATCHES(sweep::DirectoryLock(d.path.string()), InputError,
                         Catch::Matchers::Message(d.path.string() +
                                                  ": another plensim command is writing this directory; wait "
                                                  "for it to end or use another --out"));
}

TEST_CASE("dir lock: a directory can be locked again once its lock is released", "[sweep][lock]") {
    const test::TempDir d("lock_again", "plensim_sweep_");
    std::optional<sweep::DirectoryLock> first(std::in_place, d.path.string());
    first.reset();
    CHECK_NOTHROW(sweep::DirectoryLock(d.path.string()));
}

TEST_CASE("dir lock: locking leaves no file in the directory", "[sweep][lock]") {
    const test::TempDir d("lock_clean", "plensim_sweep_");
    { const sweep::DirectoryLock lock(d.path.string()); }
    CHECK(std::filesystem::is_empty(d.path));
}

TEST_CASE("dir lock: a directory that does not exist is an input error", "[sweep][lock]") {
    const test::TempDir d("lock_missing", "plensim_sweep_");
    CHECK_THROWS_AS(sweep::DirectoryLock((d.path / "absent").string()), InputError);
}
