#pragma once
// Each subcommand registers itself on the CLI11 app; its callback sets the exit status.
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/runtime/interrupt_cleanup.h"
#include "apps/sweep/dir_lock.h"
#include "kernels/calibration.h"
#include "kernels/json_text.h"
#include "kernels/plane.h"
#include "kernels/params.h"
#include "model/config/config.h"
#include "model/system/build_errors.h"

namespace plensim::app {

void register_commands(CLI::App& app, int& status);

// The whole command line: parse, run the subcommand, map errors to exit statuses (2 input error,
// 3 internal error). main() is this; sweeps call it in forked children.
int run_cli(const std::vector<std::string>& args);

void register_depth_command(CLI::App& app, int& status);
void register_render_command(CLI::App& app, int& status);
void register_run_command(CLI::App& app, int& status);
void register_sweep_command(CLI::App& app, int& status);
void register_merge_command(CLI::App& app, int& status);
void register_paper_command(CLI::App& app, int& status);
void register_check_command(CLI::App& app, int& status);

struct FrameInput;
// The model's error for a key of `cfg` it does not read on `frame` ("" when it reads them all),
// found by building the design in a forked child: a process elaborates one design only, so a
// command that checks several designs, or runs its own children afterwards, must not elaborate
// them itself. A design that cannot be built on the frame passes, or with build_errors::report is
// the error too (system::check_keys_read).
std::string keys_error_in_child(const config::Config& cfg, const FrameInput& frame,
                                system::build_errors on_build_error = system::build_errors::pass);

// The output directory of a command. The constructor creates it (InputError naming it when that
// is impossible, e.g. it is a file); the destructor removes the directories it created if they
// are still empty, so a command refused after this point leaves nothing behind; so does a signal
// that ends the process (runtime::RemovedOnInterrupt).
class OutputDir {
public:
    explicit OutputDir(const std::string& dir);
    ~OutputDir();
    OutputDir(const OutputDir&) = delete;
    OutputDir& operator=(const OutputDir&) = delete;

    // Locks the directory (sweep::DirectoryLock) for the command's lifetime. When another command
    // holds it, the directories this one made are left (the other may have made them too, and
    // writes into them now) and the lock's InputError propagates.
    [[nodiscard]] sweep::DirectoryLock lock(const std::string& dir);

private:
    void remove_created();
    std::vector<std::filesystem::path> created_;   // deepest first
    std::vector<std::unique_ptr<runtime::RemovedOnInterrupt>> removed_on_interrupt_;
};

// While alive, the staged files of the outputs at `targets` (their `.partial.<pid>` names, kernels/
// image_io.h, beside the file a symbolic link names) are removed if a signal ends the process while
// OutputFileSet writes them: a depth.pfm written past the file-size limit (SIGXFSZ) left its
// partial file behind.
class StagedOutputs {
public:
    // `partial_files`: files already named as staged (a trace's, whose name SystemC extends).
    explicit StagedOutputs(const std::vector<std::string>& targets, const std::vector<std::string>& partial_files = {});

private:
    std::vector<std::unique_ptr<runtime::RemovedOnInterrupt>> removed_on_interrupt_;
};

// One warning line on stderr per key the design sets without effect (report.json `design_notes`).
void warn_of_design_notes(const nlohmann::json& report);
// Eq. 9's object distances of `depth` (kernels/report_json.h), with the warning on stderr when
// some estimates have no real object (naming `camera_file`): what run and depth give for --camera.
nlohmann::json object_distances_warned(const DepthMap& depth, const CameraConstants& camera, const std::string& camera_file);

// A design file with `--set key=value` overrides applied (InputError naming file and line, or the command line).
config::Config load_design(const std::string& path, const std::vector<std::string>& overrides);

// Options that choose the algorithm parameters, shared by the commands that run it.
void add_algorithm_options(CLI::App& cmd, AlgorithmParams& params, std::optional<std::string>& fixed_point_spec);
void finish_algorithm_options(AlgorithmParams& params, const std::optional<std::string>& fixed_point_spec);   // given: "" is an error

}  // namespace plensim::app
