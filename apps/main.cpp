// plensim command line: one subcommand per job (see README.md).
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/runtime/allocator_tuning.h"

int main(int argc, char** argv) {
    plensim::runtime::reexec_with_tuned_allocator(argv);
    return plensim::app::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
