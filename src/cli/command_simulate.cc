#include "cli_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "shankcal/errors.h"
#include "shankcal/output_files.h"
#include "shankcal/result_io.h"
#include "shankcal/simulator.h"

namespace shankcal::cli {
namespace {

struct SimulateCommand {
  ScenarioRequest request;
  std::uint64_t seed = 1;
  std::string out_path, truth_path;

  void AddTo(CLI::App& app) {
    app.add_option("--scenario", request.scenario_path, "Scenario JSON (datasets/*.json)");
    app.add_option("--hours", request.hours,
                   "Daily-life recording of this many hours (overrides the scenario's schedule)");
    app.add_option("--seed", seed, "Random seed")->capture_default_str();
    app.add_option("--offset-deg", request.offset_initial_deg, "Initial mounting offset, deg")
        ->check(FiniteWithin(-360.0, 360.0));
    app.add_option("--drift-deg-per-h", request.offset_drift_deg_per_h, "Offset drift, deg/h")
        ->check(FiniteWithin(-360.0, 360.0));
    app.add_option("--reseat-steps", request.reseat_steps, "Number of sudden re-seat steps")
        ->check(FiniteWithin(0.0, 1000.0));
    app.add_option("--gait-model", request.gait_model,
                   "Gait model: a (symmetric, the default) or b (phase-locked coning, "
                   "for testing; overrides the scenario's)")
        ->check(CLI::IsMember({"a", "b"}));
    app.add_option("--out", out_path, "Recording CSV to write")->required();
    app.add_option("--truth", truth_path, "Truth CSV to write (t,offset_deg,bx,by,bz,activity)");
  }

  int Run() const {
    CheckOutputPath(out_path, "--out", {});
    if (!truth_path.empty()) CheckOutputPath(truth_path, "--truth", {});
    const GaitScenario scenario = ResolveScenario(request);
    const Simulation simulation = SimulateGait(scenario, seed);
    WriteRecordingCsv(out_path, simulation.recording);
    if (!truth_path.empty()) WriteTruthCsv(truth_path, simulation.truth);
    const auto& t = simulation.recording.t_s;
    const auto& truth = simulation.truth;
    std::printf("simulated '%s': %zu samples, %.2f h at %.0f Hz; offset %.2f -> %.2f deg\n",
                scenario.name.c_str(), t.size(), (t.back() - t.front()) / 3600.0,
                scenario.sample_rate_hz, truth.offset_deg.front(), truth.offset_deg.back());
    if (scenario.gait_model == "b") {
      std::printf("gait model b: functional-axis tilt %.3f deg (in the truth's offset)\n",
                  truth.functional_axis_tilt_deg);
    }
    std::printf("wrote %s%s%s\n", out_path.c_str(), truth_path.empty() ? "" : " and ",
                truth_path.c_str());
    return 0;
  }
};


}  // namespace

Subcommand AddSimulateCommand(CLI::App& parent) {
  auto command = std::make_shared<SimulateCommand>();
  CLI::App* app = parent.add_subcommand("simulate", "Synthetic gait with known truth");
  command->AddTo(*app);
  app->footer("Example: shankcal simulate --scenario datasets/day_2h.json --seed 1 --out rec.csv --truth truth.csv");
  return {app, [command](const std::string& command_line) { (void)command_line; return command->Run(); }};
}

}  // namespace shankcal::cli
