// plensim command line: one subcommand per job (see README.md).
#include <string>
#include <vector>

#include "apps/commands.h"

int main(int argc, char** argv) { return plensim::app::run_cli(std::vector<std::string>(argv + 1, argv + argc)); }
