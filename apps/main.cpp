// plensim command line: one subcommand per job (see README.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "apps/commands.h"
#include "kernels/errors.h"

int main(int argc, char** argv) {
    CLI::App app{"plensim: cycle-approximate SystemC/TLM-2.0 model of the ZCU102 plenoptic depth accelerator"};
    app.require_subcommand(1);
    int status = 0;
    plensim::app::register_commands(app, status);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const plensim::InputError& e) {
        std::fprintf(stderr, "plensim: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "plensim: internal error: %s\n", e.what());
        return 3;
    }
    return status;
}
