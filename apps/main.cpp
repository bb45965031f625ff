// plensim command line: one subcommand per job (see README.md).
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/runtime/allocator_tuning.h"
#include "apps/runtime/interrupt_cleanup.h"

int main(int argc, char** argv) {
    plensim::runtime::tune_allocator();
    plensim::runtime::install_interrupt_cleanup();
    return plensim::app::run_cli(std::vector<std::string>(argv + 1, argv + argc));
}
