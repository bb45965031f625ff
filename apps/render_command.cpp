// plensim render: the synthetic focused-plenoptic camera (docs/synthetic-camera.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/commands.h"
#include "apps/sweep/dir_lock.h"
#include "apps/runtime/memory_budget.h"
#include "kernels/errors.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

namespace plensim::app {
namespace {

// A warning when part of the truth lies at v < 1. Such a point is seen by the lenses whose centre is
// within r_L * v of it (its image in lens c is at c + (x_v - c) / v, Eq. 6-8), so by one lens at
// most: no pair of micro-images holds it, and no depth can be estimated there (the search drops v < 1,
// docs/algorithm.md). Empty when every truth value is at least 1.
std::string truth_below_one_warning(const DepthMap& truth, const std::string& scene) {
    std::size_t with_truth = 0, below = 0;
    float lowest = 1.0F;
    for (const float v : truth.data) {
        if (!(v > 0.0F)) continue;   // no truth: no surface seen, or not a valid pixel
        ++with_truth;
        if (v < 1.0F) ++below;
        lowest = std::min(lowest, v);
    }
    if (below == 0) return {};
    // The figures in a fixed buffer, the scene's name (any length) beside them.
    char figures[256];
    std::snprintf(figures, sizeof figures,
                  "%.1f %% of the pixels with a truth value see a virtual depth below 1 (down to %.3g), which lies in one "
                  "micro-image only: no depth can be estimated there\n",
                  100.0 * static_cast<double>(below) / static_cast<double>(with_truth), lowest);
    return std::string("plensim: warning: ") + scene + ": " + figures;
}

}  // namespace

void register_render_command(CLI::App& app, int& status) {
    struct Options {
        std::string scene;
        std::string out_dir;
        bool list = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("render", "render a synthetic raw image, its calibration and ground truth");
    cmd->add_option("scene", opt->scene, "built-in scene name or a scene YAML file");
    cmd->add_option("--out", opt->out_dir, "output directory (required unless --list)");
    cmd->add_flag("--list", opt->list, "list the built-in scenes");
    cmd->callback([opt, &status] {
        if (opt->list) {
            for (const std::string& name : builtin_scene_names()) std::printf("%s\n", name.c_str());
            status = 0;
            return;
        }
        if (opt->scene.empty() || opt->out_dir.empty())
            throw CLI::RequiredError(opt->scene.empty() && opt->out_dir.empty() ? "SCENE and --out are required"
                                     : opt->scene.empty()                        ? "SCENE is required"
                                                                                 : "--out is required",
                                     CLI::ExitCodes::RequiredError);
        // A built-in scene's name wins over a directory of that name (often the render's own output);
        // another directory is refused by the reader as such.
        const std::vector<std::string> builtin = builtin_scene_names();
        const bool is_builtin = std::find(builtin.begin(), builtin.end(), opt->scene) != builtin.end();
        // Anything else there (a directory, /dev/null, a FIFO, a dangling link) goes to the reader, which says what it is.
        std::error_code ec;
        const bool is_file = std::filesystem::is_regular_file(opt->scene, ec) ||
                             (std::filesystem::exists(std::filesystem::symlink_status(opt->scene, ec)) && !is_builtin) ||
                             opt->scene.ends_with(".yaml") ||
                             opt->scene.ends_with(".yml") || opt->scene.ends_with(".json");
        const SceneDescription scene = is_file ? read_scene_yaml(opt->scene) : builtin_scene(opt->scene);
        // A frame too large for this machine is refused before the work, not killed part-way.
        const std::uint64_t need = render_peak_bytes(scene);
        if (const auto available = runtime::available_memory_bytes(); available && need > *available)
            throw InputError(located(opt->scene, 0, "rendering " + std::to_string(scene.width_px) + " x " +
                                                        std::to_string(scene.height_px) + " px needs about " +
                                                        runtime::memory_size_text(need) + " of memory, " +
                                                        runtime::memory_size_text(*available) +
                                                        " are available; render a smaller frame"));
        const RenderedScene rendered = render_scene(scene);
        OutputDir output_dir(opt->out_dir);
        const sweep::DirectoryLock output_lock = output_dir.lock(opt->out_dir);   // a second command into it would mix two scenes' files
        const StagedOutputs staged(rendered_scene_files(opt->out_dir).all());
        write_rendered_scene(rendered, opt->out_dir);
        std::printf("render: scene '%s' %dx%d written to %s\n", scene.name.c_str(), rendered.raw.width,
                    rendered.raw.height, opt->out_dir.c_str());
        std::fputs(truth_below_one_warning(rendered.truth, opt->scene).c_str(), stderr);
        status = 0;
    });
}

}  // namespace plensim::app
