#pragma once
// Where the shipped configs/ tree (designs, paper rows, platform, sweeps) is found at run time.
#include <filesystem>
#include <string>

namespace plensim::app {

// In order: the environment variable PLENSIM_CONFIG_DIR when set and not empty; the installed
// layout <prefix>/share/plensim/configs beside <prefix>/bin/plensim; the source tree's configs/
// the binary was built from. Never throws: a directory without the expected file is reported by
// whoever opens that file, with the full path.
std::filesystem::path config_dir();

// The design `run` and `check` use when none is given: the paper's final design, designs/final.yaml.
std::string default_design_path();

}  // namespace plensim::app
