// plensim render: the synthetic focused-plenoptic camera (docs/synthetic-camera.md).
#include <algorithm>
#include <filesystem>

#include "apps/commands.h"
#include "apps/runtime/memory_budget.h"
#include "kernels/errors.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

namespace plensim::app {

void register_render_command(CLI::App& app, int& status) {
    struct Options {
        std::string scene;
        std::string out_dir;
        bool list = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App* cmd = app.add_subcommand("render", "render a synthetic raw image, its calibration and ground truth");
    cmd->add_option("scene", opt->scene, "built-in scene name or a scene YAML file");
    cmd->add_option("--out", opt->out_dir, "output directory");
    cmd->add_flag("--list", opt->list, "list the built-in scenes");
    cmd->callback([opt, &status] {
        if (opt->list) {
            for (const std::string& name : builtin_scene_names()) std::printf("%s\n", name.c_str());
            status = 0;
            return;
        }
        if (opt->scene.empty() || opt->out_dir.empty()) throw CLI::RequiredError("SCENE and --out");
        // A built-in scene's name wins over a directory of that name (often the render's own output);
        // another directory is refused by the reader as such.
        const std::vector<std::string> builtin = builtin_scene_names();
        const bool is_builtin = std::find(builtin.begin(), builtin.end(), opt->scene) != builtin.end();
        const bool is_file = std::filesystem::is_regular_file(opt->scene) ||
                             (std::filesystem::is_directory(opt->scene) && !is_builtin) || opt->scene.ends_with(".yaml") ||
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
        const OutputDir output_dir(opt->out_dir);
        write_rendered_scene(rendered, opt->out_dir);
        std::printf("render: scene '%s' %dx%d written to %s\n", scene.name.c_str(), rendered.raw.width,
                    rendered.raw.height, opt->out_dir.c_str());
        status = 0;
    });
}

}  // namespace plensim::app
