// Grid matching speed (docs/recognition.md): reference against bit-plane evaluations, global
// recognition search against 1 to 1,000 stored place grids, registration, and sensor fusion.
// Grids are synthetic room-like places swept with the real sensor models. The summary at the
// end prints the fast / reference ratio from the medians (or the single runs).
#include <algorithm>
#include <benchmark/benchmark.h>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "controller/match/global_search.hpp"
#include "controller/match/hill_climb.hpp"
#include "controller/match/multi_grid_search.hpp"
#include "controller/match/reference_score.hpp"
#include "hal/io/robot_config_file.hpp"
#include "tests/support/match_test_scenes.hpp"

namespace {

using namespace magellan;
using controller::grid::EvidenceGrid;
using controller::match::CellTransform;
using controller::match::GlobalSearch;
using controller::match::Metric;
using controller::match::PooledGrid;
using controller::match::RotatedGridSet;
using controller::match::SearchStatus;
namespace testing = controller::testing;

constexpr int kWindow = 5;

struct World {
  hal::RobotConfig robot = hal::io::default_robot_config();
  controller::grid::SensorFuser fuser{{}, robot};
  std::vector<testing::Scene> scenes;
  std::vector<std::unique_ptr<EvidenceGrid>> stored;
  std::vector<std::unique_ptr<PooledGrid>> pooled;
  EvidenceGrid rec;  // place 0 swept again from another pose
  hal::Pose2 rec_truth{0.23, -0.17, 2.1};
  std::unique_ptr<RotatedGridSet> set;

  World() {
    set = std::make_unique<RotatedGridSet>(controller::match::RotatedGridSetOptions{}, 128, 128);
    grow(1);
    testing::sweep(rec, fuser, robot, scenes[0], rec_truth, rec_truth);
    set->prepare(rec);
  }
  // Ensures at least n stored places exist (one sweep at each room's origin).
  void grow(std::size_t n) {
    hal::Rng rng(1000 + stored.size());
    while (stored.size() < n) {
      scenes.push_back(testing::random_room(rng));
      stored.push_back(std::make_unique<EvidenceGrid>());
      testing::sweep(*stored.back(), fuser, robot, scenes.back(), {}, {});
      pooled.push_back(std::make_unique<PooledGrid>(
          controller::match::PooledGridOptions{GlobalSearch::required_block(kWindow)}, 128, 128));
      pooled.back()->prepare(*stored.back());
    }
  }
};

World& world() {
  static World w;
  return w;
}

// Lattice transforms around the truth, the kind a search evaluates.
std::vector<std::pair<int, CellTransform>> transforms(const World& w) {
  std::vector<std::pair<int, CellTransform>> out;
  hal::Rng rng(5);
  const int k0 = w.set->nearest_index(w.rec_truth.theta);
  for (int i = 0; i < 256; ++i) {
    const int k = (k0 + 360 + int(rng.below(61)) - 30) % 360;
    const int x = int(rng.below(2 * kWindow + 1)) - kWindow + 2;
    const int y = int(rng.below(2 * kWindow + 1)) - kWindow - 1;
    out.push_back({k, {double(x), double(y), w.set->angle(k)}});
  }
  return out;
}

void BM_ReferenceScore(benchmark::State& state) {
  World& w = world();
  const auto ts = transforms(w);
  const Metric m = static_cast<Metric>(state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        controller::match::reference_score(w.rec, *w.stored[0], ts[i].second, m));
    i = (i + 1) % ts.size();
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReferenceScore)->Arg(0)->Arg(1)->ArgName("known_only")->Unit(benchmark::kMicrosecond);

void BM_FastScore(benchmark::State& state) {
  World& w = world();
  const auto ts = transforms(w);
  const Metric m = static_cast<Metric>(state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& t = ts[i];
    benchmark::DoNotOptimize(controller::match::fast_score(*w.set, t.first, *w.pooled[0], 0,
                                                           int(t.second.x), int(t.second.y), m));
    i = (i + 1) % ts.size();
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FastScore)->Arg(0)->Arg(1)->ArgName("known_only")->Unit(benchmark::kMicrosecond);

// Building the 360 rotated copies of one recognition grid (once per recognition).
void BM_RotateRecognitionGrid(benchmark::State& state) {
  World& w = world();
  RotatedGridSet set({}, 128, 128);
  for (auto _ : state) benchmark::DoNotOptimize(set.prepare(w.rec));
}
BENCHMARK(BM_RotateRecognitionGrid)->Unit(benchmark::kMillisecond);

// Place recognition: rotate the recognition grid, then MultiGridSearch over the stored places
// (360 deg, +-5 cells per grid, the two best grids exact, the winner refined).
void BM_GlobalRecognition(benchmark::State& state) {
  World& w = world();
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  w.grow(n);
  std::vector<const PooledGrid*> grids;
  for (std::size_t i = 0; i < n; ++i) grids.push_back(w.pooled[i].get());
  RotatedGridSet set({}, 128, 128);
  controller::match::MultiGridSearchOptions options;
  options.max_grids = int(n);
  controller::match::MultiGridSearch search(options, 360);
  for (auto _ : state) {
    set.prepare(w.rec);
    search.start(set, grids, Metric::kThreeState);
    search.step(INT64_MAX);
    benchmark::DoNotOptimize(search.best().score);
  }
  state.counters["grids"] = double(n);
  state.counters["evals_per_grid"] = double(search.evaluations()) / n;
  state.counters["recognized"] = search.best_index() == 0;
  state.counters["place_margin"] = search.place_margin();
}
BENCHMARK(BM_GlobalRecognition)
    ->Arg(1)
    ->Arg(7)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->ArgName("grids")
    ->Unit(benchmark::kMillisecond);

// The paper's recognition over the same places: a hill climb per grid from the identity (it
// needs a heading prior: the recognition grid is swept within 5 deg of the stored heading).
void BM_PaperRecognition(benchmark::State& state) {
  World& w = world();
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  w.grow(n);
  std::vector<const PooledGrid*> grids;
  for (std::size_t i = 0; i < n; ++i) grids.push_back(w.pooled[i].get());
  EvidenceGrid rec;
  const hal::Pose2 at{0.23, -0.17, hal::deg_to_rad(3.0)};
  testing::sweep(rec, w.fuser, w.robot, w.scenes[0], at, at);
  controller::match::MultiGridSearchOptions options;
  options.max_grids = int(n);
  controller::match::MultiGridSearch search(options, 360);
  for (auto _ : state) {
    search.start_paper(rec, grids, Metric::kThreeState, {});
    search.step(INT64_MAX);
    benchmark::DoNotOptimize(search.best().score);
  }
  state.counters["grids"] = double(n);
  state.counters["evals_per_grid"] = double(search.evaluations()) / n;
  state.counters["recognized"] = search.best_index() == 0;
}
BENCHMARK(BM_PaperRecognition)->Arg(7)->ArgName("grids")->Unit(benchmark::kMillisecond);

// The same places, each searched in full (exact best, heading runner-up, refinement).
void BM_GlobalSearchEveryGrid(benchmark::State& state) {
  World& w = world();
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  w.grow(n);
  RotatedGridSet set({}, 128, 128);
  GlobalSearch search({}, 360);
  std::int64_t evaluations = 0, reference = 0;
  int correct = 0;
  for (auto _ : state) {
    set.prepare(w.rec);
    int best = -1;
    std::size_t best_i = 0;
    evaluations = reference = 0;
    for (std::size_t i = 0; i < n; ++i) {
      search.start(set, *w.pooled[i], Metric::kThreeState);
      search.step(INT64_MAX);
      evaluations += search.result().evaluations;
      reference += search.result().reference_evaluations;
      if (search.result().score > best) best = search.result().score, best_i = i;
    }
    correct = best_i == 0;
    benchmark::DoNotOptimize(best);
  }
  state.counters["grids"] = double(n);
  state.counters["evals_per_grid"] = double(evaluations) / n;
  state.counters["ref_evals_per_grid"] = double(reference) / n;
  state.counters["recognized"] = correct;
}
BENCHMARK(BM_GlobalSearchEveryGrid)
    ->Arg(1)
    ->Arg(7)
    ->Arg(100)
    ->ArgName("grids")
    ->Unit(benchmark::kMillisecond);

// Registration as continuous localization uses it: +-6 in, +-2 deg, unknown never scores.
void BM_Registration(benchmark::State& state) {
  World& w = world();
  controller::match::HillClimb h({});
  const CellTransform truth = controller::match::from_pose(w.rec_truth, w.rec.resolution());
  const CellTransform start{truth.x + 1.1, truth.y - 0.9, truth.theta + hal::deg_to_rad(1.7)};
  std::int64_t evaluations = 0;
  for (auto _ : state) {
    h.start(w.rec, *w.stored[0], Metric::kKnownOnly, start);
    h.step(INT64_MAX);
    evaluations = h.evaluations();
  }
  state.counters["evals"] = double(evaluations);
}
BENCHMARK(BM_Registration)->Unit(benchmark::kMillisecond);

// Fusing one SensorFrame (16 sonar, 16 IR, a 21-ray laser scan).
void BM_FuseFrame(benchmark::State& state) {
  World& w = world();
  const hal::SensorFrame f = testing::render_frame(w.scenes[0], w.robot, {0.1, 0.2}, 0.3, true);
  EvidenceGrid g;
  for (auto _ : state) benchmark::DoNotOptimize(w.fuser.fuse(g, {0.1, 0.2, 0.3}, f));
}
BENCHMARK(BM_FuseFrame)->Unit(benchmark::kMicrosecond);

// Keeps the per-benchmark medians (or the single run) to print the ratio at the end.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const bool aggregate = r.run_type == Run::RT_Aggregate;
      if (aggregate && r.aggregate_name != "median") continue;
      std::string name =
          r.run_name.function_name + (r.run_name.args.empty() ? "" : "/" + r.run_name.args);
      if (!aggregate && medians_.count(name) && has_median_[name]) continue;
      if (!medians_.count(name)) order_.push_back(name);
      medians_[name] = r.GetAdjustedRealTime();
      cpu_[name] = r.GetAdjustedCPUTime();
      if (aggregate) has_median_[name] = true;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const char* arg : {"known_only:0", "known_only:1"}) {
      const std::string ref = std::string("BM_ReferenceScore/") + arg;
      const std::string fast = std::string("BM_FastScore/") + arg;
      if (!medians_.count(ref) || !medians_.count(fast)) continue;
      std::printf(
          "summary %s: reference %.3f us/eval (cpu %.3f), fast %.4f us/eval (cpu %.4f), "
          "fast/reference speed ratio %.1fx (cpu %.1fx)\n",
          arg, medians_[ref], cpu_[ref], medians_[fast], cpu_[fast], medians_[ref] / medians_[fast],
          cpu_[ref] / cpu_[fast]);
    }
    for (const std::string& name : order_) {
      if (name.rfind("BM_Global", 0) == 0 || name.rfind("BM_Rotate", 0) == 0 ||
          name.rfind("BM_Paper", 0) == 0)
        std::printf("summary %s: %.2f ms (cpu %.2f ms)\n", name.c_str(), medians_[name],
                    cpu_[name]);
    }
  }

 private:
  std::vector<std::string> order_;
  std::map<std::string, double> medians_;
  std::map<std::string, double> cpu_;
  std::map<std::string, bool> has_median_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
