#include "apps/commands.h"

#include <filesystem>

#include "kernels/errors.h"

namespace plensim::app {

void register_commands(CLI::App& app, int& status) {
    register_depth_command(app, status);
    register_render_command(app, status);
    register_run_command(app, status);
    register_sweep_command(app, status);
    register_merge_command(app, status);
    register_paper_command(app, status);
}

void prepare_output_dir(const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw InputError(located(dir, 0, "cannot create the output directory" + (ec ? ": " + ec.message() : std::string())));
}

void add_algorithm_options(CLI::App& cmd, AlgorithmParams& p, std::string& fixed_point_spec) {
    cmd.add_option("--window", p.census_window, "census window size: 3, 5 or 7")->capture_default_str();
    cmd.add_option("--l-max", p.l_max, "largest baseline searched, in lens diameters")->capture_default_str();
    cmd.add_option("--match-threshold", p.match_threshold_bits, "Hamming cost at or below which a target matches")
        ->capture_default_str();
    cmd.add_flag("--lens-type-ranges", p.use_lens_type_depth_range,
                 "reject estimates outside the reference lens type's depth range");
    cmd.add_option("--fixed", fixed_point_spec, "fixed-point depth arithmetic as I.F bits, e.g. 8.8 (default: float32)");
    cmd.add_option("--threads", p.threads, "worker threads of the golden model")->capture_default_str();
}

void finish_algorithm_options(AlgorithmParams& p, const std::string& spec) {
    if (!spec.empty()) {
        const auto dot = spec.find('.');
        try {
            if (dot == std::string::npos) throw std::invalid_argument("no dot");
            p.fixed_point.integer_bits = std::stoi(spec.substr(0, dot));
            p.fixed_point.fraction_bits = std::stoi(spec.substr(dot + 1));
        } catch (const std::exception&) {
            throw InputError("--fixed: expected I.F, e.g. 8.8, got '" + spec + "'");
        }
        p.arithmetic = DepthArithmetic::fixed_point;
    }
    p.validate();
}

}  // namespace plensim::app
