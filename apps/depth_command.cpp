// plensim depth: the golden model on one raw image, with outputs for people and programs.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/sweep/dir_lock.h"
#include "apps/frame_input.h"
#include "kernels/depth.h"
#include "kernels/errors.h"
#include "kernels/metrics.h"
#include "kernels/golden.h"
#include "kernels/image_io.h"
#include "kernels/report_json.h"

namespace plensim::app {

void register_depth_command(CLI::App& app, int& status) {
    struct Options {
        FrameInputOptions input;
        std::string out_dir;
        AlgorithmParams params;
        std::optional<std::string> fixed;   // --fixed given (an empty value is an error, not float32)
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("depth", "estimate a virtual-depth map with the golden C++ model");
    add_frame_input_options(*cmd, opt->input);
    add_algorithm_options(*cmd, opt->params, opt->fixed);
    cmd->add_option("--out", opt->out_dir, "output directory")->required();
    cmd->callback([opt, &status] {
        finish_algorithm_options(opt->params, opt->fixed);
        const std::filesystem::path out(opt->out_dir);
        check_outputs_spare_inputs(opt->input, {{"depth.pfm", (out / "depth.pfm").string()},
                                                {"depth.png", (out / "depth.png").string()},
                                                {"summary.json", (out / "summary.json").string()}});
        const FrameInput frame = load_frame_input(opt->input);
        const GoldenResult result = run_golden_model(frame.image, frame.calibration, opt->params);
        print_input_warnings(frame);
        // Predicted from the search's reach, or else measured in the depth map (a lens type's
        // depth_max bounded the prediction): at most one of the two is said.
        for (const std::string& saturation : {fixed_point_saturation(result.plan, frame.calibration, opt->params),
                                              unpredicted_saturation_warning(result.depth, result.plan, frame.calibration, opt->params)})
            if (!saturation.empty()) std::fprintf(stderr, "plensim: warning: --fixed: %s\n", saturation.c_str());

        nlohmann::json summary;
        summary["input"] = frame.description;
        summary["params"] = params_to_json(opt->params);
        summary["geometry"] = geometry_to_json(result.geometry, result.plan);
        summary["work"] = work_to_json(result.matches.work);
        const DepthMetrics metrics =
            compute_metrics(result.depth, result.geometry.valid, frame.truth ? &*frame.truth : nullptr);
        summary["metrics"] = metrics_to_json(metrics, frame.truth.has_value());
        summary["saturated_estimates"] = saturated_estimates(result.depth, opt->params);   // at the fixed point's largest value
        summary["flat_window_estimates"] = flat_window_estimates(frame.image, result.depth, opt->params.census_window);
        print_flat_window_warning(frame, summary["flat_window_estimates"].get<std::size_t>(), metrics.valid_pixels, opt->params.census_window);
        if (frame.camera.present()) summary["object_distance"] = object_distances_warned(result.depth, frame.camera, frame.camera_file);
        summary["timing_ms"] = {{"preprocessing", result.times.preprocessing_ms},
                                {"census", result.times.census_ms},
                                {"best_match", result.times.best_match_ms},
                                {"depth_evaluation", result.times.depth_ms},
                                {"total", result.times.total_ms}};

        // Everything is computed before the first file is written; the files are staged, then renamed together.
        OutputDir output_dir(opt->out_dir);
        const sweep::DirectoryLock output_lock = output_dir.lock(opt->out_dir);   // a second command into it would mix their files
        const std::filesystem::path dir(opt->out_dir);
        const StagedOutputs staged({(dir / "depth.pfm").string(), (dir / "depth.png").string(), (dir / "summary.json").string()});
        OutputFileSet files;   // all three or none
        files.add_pfm((dir / "depth.pfm").string(), result.depth);
        files.add_depth_png((dir / "depth.png").string(), result.depth);
        files.add_text((dir / "summary.json").string(), json_text(summary, 2) + "\n");
        // An earlier `plensim run`'s report of the depth map replaced here would pass for this one's.
        for (const char* stale : {"report.json", "report.txt", "resolved_config.yaml"}) files.remove_at_commit((dir / stale).string());
        files.commit();
        std::printf("depth: %zu estimates of %zu valid pixels (density %.3f)", metrics.valid_pixels,
                    metrics.area_pixels, metrics.density);
        if (frame.truth) std::printf(", %s", accuracy_text(metrics).c_str());
        std::printf(", %.2f ms; wrote %s\n", result.times.total_ms, opt->out_dir.c_str());
        status = 0;
    });
}

}  // namespace plensim::app
