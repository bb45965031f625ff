// Golden-model speed per stage and per frame on the embedded default scene (docs/performance.md).
// The threaded benchmarks report process CPU time (all threads) in the CPU column.
// On machines where page faults are expensive, run also with
//   GLIBC_TUNABLES=glibc.malloc.mmap_threshold=1000000000:glibc.malloc.trim_threshold=4000000000
// so that freed frames are reused instead of fresh pages (steady-state frame loop).
#include <benchmark/benchmark.h>

#include "apps/runtime/allocator_tuning.h"

#include "kernels/golden.h"
#include "kernels/scenes.h"
#include "kernels/synth_camera.h"

namespace {

using namespace plensim;

struct Frame {
    RenderedScene scene = render_scene(builtin_scene("r5_default"));
    AlgorithmParams params;
    LensLattice lattice{scene.calibration, scene.raw.width, scene.raw.height};
    MlaGeometry geometry = compute_mla_geometry(lattice, scene.calibration, scene.raw.width, scene.raw.height);
    SearchPlan plan = make_search_plan(lattice, geometry, params);
    Plane<CensusCode> census = census_transform(scene.raw, geometry, CensusShape::of(params));
    BestMatchResult matches = best_match(census, geometry, plan, params);
};

const Frame& frame() {
    static const Frame f;   // rendered once per benchmark process
    return f;
}

void BM_Preprocessing(benchmark::State& state) {
    const Frame& f = frame();
    for (auto _ : state) {
        const LensLattice lattice(f.scene.calibration, f.scene.raw.width, f.scene.raw.height);
        benchmark::DoNotOptimize(compute_mla_geometry(lattice, f.scene.calibration, f.scene.raw.width, f.scene.raw.height));
    }
}
BENCHMARK(BM_Preprocessing)->Unit(benchmark::kMillisecond);

void BM_Census(benchmark::State& state) {
    const Frame& f = frame();
    for (auto _ : state) benchmark::DoNotOptimize(census_transform(f.scene.raw, f.geometry, CensusShape::of(f.params)));
}
BENCHMARK(BM_Census)->Unit(benchmark::kMillisecond);

// The census of a camera's frames: labels prepared once (FrameCensus), the codes into a reused plane.
void BM_FrameCensus(benchmark::State& state) {
    const Frame& f = frame();
    FrameCensus census(f.geometry, CensusShape::of(f.params));
    Plane<CensusCode> out;
    for (auto _ : state) {
        census.transform(f.scene.raw, out);
        benchmark::DoNotOptimize(out.data.data());
    }
}
BENCHMARK(BM_FrameCensus)->Unit(benchmark::kMillisecond);

void BM_BestMatch(benchmark::State& state) {
    const Frame& f = frame();
    AlgorithmParams p = f.params;
    p.threads = static_cast<int>(state.range(0));
    for (auto _ : state) benchmark::DoNotOptimize(best_match(f.census, f.geometry, f.plan, p));
}
// Process CPU time (all threads) in the CPU column; wall time in the Time column.
BENCHMARK(BM_BestMatch)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

void BM_DepthEvaluation(benchmark::State& state) {
    const Frame& f = frame();
    for (auto _ : state)
        benchmark::DoNotOptimize(evaluate_depth(f.matches, f.plan, f.geometry, f.scene.calibration, f.params));
}
BENCHMARK(BM_DepthEvaluation)->Unit(benchmark::kMillisecond);

void BM_WholeFrame(benchmark::State& state) {
    const Frame& f = frame();
    AlgorithmParams p = f.params;
    p.threads = static_cast<int>(state.range(0));
    for (auto _ : state) benchmark::DoNotOptimize(run_golden_model(f.scene.raw, f.scene.calibration, p));
}
BENCHMARK(BM_WholeFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// A camera's stream: the set-up (geometry, plan, search labels) done once by GoldenModel, each frame
// through census, best match and depth evaluation into the previous frame's planes.
void BM_StreamFrame(benchmark::State& state) {
    const Frame& f = frame();
    AlgorithmParams p = f.params;
    p.threads = static_cast<int>(state.range(0));
    GoldenModel model(f.scene.calibration, f.scene.raw.width, f.scene.raw.height, p);
    GoldenFrame out;
    for (auto _ : state) {
        model.run(f.scene.raw, out);
        benchmark::DoNotOptimize(out.depth.data.data());
    }
}
BENCHMARK(BM_StreamFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();

// The camera's set-up alone (GoldenModel's constructor).
void BM_CameraSetup(benchmark::State& state) {
    const Frame& f = frame();
    for (auto _ : state) {
        GoldenModel model(f.scene.calibration, f.scene.raw.width, f.scene.raw.height, f.params);
        benchmark::DoNotOptimize(model.setup_ms());
    }
}
BENCHMARK(BM_CameraSetup)->Unit(benchmark::kMillisecond);

}  // namespace

// As the plensim CLI runs: the allocator tuned (apps/runtime/allocator_tuning.h); set
// PLENSIM_DEFAULT_ALLOCATOR=1 in the environment to measure with glibc's defaults.
int main(int argc, char** argv) {
    plensim::runtime::tune_allocator();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
