// `rail_planner simulate --config FILE [--tasks FILE | --rate PER_HOUR]
// --robots N --hours H [--faults MTBF,MTTR] [--delays PER_HOUR[,MEAN_S]] [--faults-until S]
// [--speed-noise S] [--dispatcher regret|greedy] [--horizon S] [--window T0,T1]
// --seed S --out DIR`: runs sim::Simulator and prints its metrics table.
// Progress goes to stderr: a bar on a terminal, plain lines otherwise. DIR
// gets trace.jsonl, spacetime.svg (the window's plans) and throughput.svg;
// they are written into a temporary directory inside DIR and renamed into
// place at the end, so a failed run leaves nothing half-written. Bad files:
// the loader's error (file, line, key) and exit 2; bad flags: CLI11's code;
// exit 3 when the safety checker found a violation, a plan failed the
// validator or a delivery was lost.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "rail_planner/io/spacetime_svg.hpp"
#include "rail_planner/io/svg_plot.hpp"
#include "rail_planner/sim/simulator.hpp"
#include "rail_planner/tasks/task_loader.hpp"
#include "rail_planner/track/workshop_loader.hpp"

namespace rail_planner::cli {
namespace {

namespace fs = std::filesystem;

struct SimulateArguments {
  std::string config;
  std::string tasks;
  double rate_per_hour = 0.0;
  std::size_t robots = 0;
  double hours = 1.0;
  std::string faults;  // "MTBF,MTTR"
  std::string delays;  // "PER_HOUR[,MEAN_S]"
  double faults_until_s = -1.0;  // < 0: faults and delays all run long
  double speed_noise = 0.0;
  std::string dispatcher = "regret";
  double horizon_s = 0.0;
  double late_tolerance_s = 0.0;
  std::string window;  // "T0,T1"
  bool validate = false;
  bool no_pass_order = false;
  std::uint64_t seed = 1;
  std::string out;
};

/// "a,b" → {a, b} (one number: {a}); nullopt unless every part is a finite number.
std::optional<std::vector<double>> numbers(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      const double v = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(v)) return std::nullopt;
      out.push_back(v);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return out;
}

CLI::Validator pairOf(const char* what, std::size_t min_parts) {
  return CLI::Validator(
      [what, min_parts](std::string& text) -> std::string {
        const auto v = numbers(text);
        if (!v || v->size() < min_parts || v->size() > 2) return std::string("expected ") + what;
        for (const double x : *v) {
          if (!(x > 0.0)) return std::string("expected ") + what + ", each > 0";
        }
        return "";
      },
      what);
}

/// Writes `text` to `dir/name`. @throw std::runtime_error when it cannot
void writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream out(dir / name, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
}

class Progress {
 public:
  explicit Progress(bool tty) : tty_(tty) {}
  void operator()(common::Time now, common::Time end) {
    const double fraction = end > 0.0 ? std::min(1.0, now / end) : 1.0;
    if (tty_) {
      const int filled = static_cast<int>(std::round(fraction * 30.0));
      std::fprintf(stderr, "\r[%s%s] %3.0f %%  %.2f / %.2f h", std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(30 - filled), ' ').c_str(), 100.0 * fraction, now / 3600.0,
                   end / 3600.0);
      std::fflush(stderr);
    } else if (fraction >= next_) {
      std::fprintf(stderr, "simulate: %.2f of %.2f h simulated (%.0f %%)\n", now / 3600.0, end / 3600.0, 100.0 * fraction);
      next_ = std::floor(fraction * 10.0 + 1e-9) / 10.0 + 0.1;
    }
  }
  void done() const {
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_;
  double next_ = 0.0;
};

io::LineChart throughputChart(const sim::SimResult& r, double hours) {
  const double span_s = hours * 3600.0;
  const int bins = static_cast<int>(std::clamp(std::ceil(hours * 4.0), 4.0, 48.0));
  const double width = span_s / bins;
  std::vector<double> per_bin(static_cast<std::size_t>(bins), 0.0);
  for (const common::Time t : r.completions) {
    per_bin[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>(t / width)))] += 1.0;
  }
  io::PlotSeries rate{"per interval", {}, {}, "", false, true};
  io::PlotSeries mean{"mean so far", {}, {}, "", true, false};
  double total = 0.0;
  for (int i = 0; i < bins; ++i) {
    total += per_bin[static_cast<std::size_t>(i)];
    const double end_h = (i + 1) * width / 3600.0;
    rate.x.push_back(end_h - 0.5 * width / 3600.0);
    rate.y.push_back(per_bin[static_cast<std::size_t>(i)] * 3600.0 / width);
    mean.x.push_back(end_h);
    mean.y.push_back(total / end_h);
  }
  io::LineChart chart;
  chart.title = "Throughput against time";
  chart.x_label = "simulated time (h)";
  chart.y_label = "deliveries per hour";
  chart.series = {rate, mean};
  chart.x_min = 0.0;
  chart.x_max = hours;
  return chart;
}

void runSimulate(const SimulateArguments& args) {
  // Everything is read and checked before DIR is touched.
  sim::SimScenario scenario;
  scenario.workshop = track::loadWorkshopConfig(args.config);
  if (!args.tasks.empty()) {
    const tasks::TaskConfig config = tasks::loadTaskConfig(args.tasks, scenario.workshop);
    scenario.delivery = config.setup;
    scenario.notifications = config.notifications;
  } else {
    scenario.delivery = sim::workshopDeliverySetup(scenario.workshop);
    scenario.rate_per_hour = args.rate_per_hour;
  }
  scenario.delivery = sim::withFleet(scenario.workshop, scenario.delivery, args.robots);
  sim::SimulatorOptions options;
  options.hours = args.hours;
  options.seed = args.seed;
  options.validate_plans = args.validate;
  options.pass_order = !args.no_pass_order;
  options.speed_noise = args.speed_noise;
  options.dispatcher = args.dispatcher == "greedy" ? tasks::Algorithm::Greedy : tasks::Algorithm::RegretLocalSearch;
  if (args.horizon_s > 0.0) options.horizon_s = args.horizon_s;
  if (args.late_tolerance_s > 0.0) options.late_tolerance_s = args.late_tolerance_s;
  if (!args.faults.empty()) {
    const auto v = *numbers(args.faults);
    options.faults.mtbf_s = v[0];
    options.faults.mttr_s = v.size() > 1 ? v[1] : options.faults.mttr_s;
  }
  if (args.faults_until_s >= 0.0) options.faults.random_until_s = args.faults_until_s;
  if (!args.delays.empty()) {
    const auto v = *numbers(args.delays);
    options.faults.delays_per_hour = v[0];
    if (v.size() > 1) options.faults.delay_mean_s = v[1];
  }
  if (!args.window.empty()) {
    const auto v = *numbers(args.window);
    options.window_from_s = v[0];
    options.window_to_s = v.size() > 1 ? v[1] : v[0] + 600.0;
  } else {
    options.window_to_s = std::min(600.0, args.hours * 3600.0);
  }
  const sim::Simulator simulator(scenario, options);  // throws on what it cannot use

  fs::create_directories(args.out);
  const fs::path staging = fs::path(args.out) / (".simulate-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    std::ofstream trace(staging / "trace.jsonl", std::ios::binary);
    options.trace = &trace;
    Progress progress(::isatty(::fileno(stderr)) != 0);
    options.progress = [&progress](common::Time now, common::Time end) { progress(now, end); };
    options.progress_every_s = std::max(1.0, args.hours * 3600.0 / 200.0);
    const sim::SimResult r = sim::Simulator(scenario, options).run();
    progress.done();
    trace.close();
    if (!trace) throw std::runtime_error("cannot write " + (staging / "trace.jsonl").string());

    io::SpaceTimeOptions st;
    char title[160];
    std::snprintf(title, sizeof(title), "Plans driven from %.0f s to %.0f s (%zu robots, seed %llu)",
                  options.window_from_s, options.window_to_s, r.metrics.robots,
                  static_cast<unsigned long long>(args.seed));
    st.title = title;
    st.labels = r.window_labels;
    st.t_max = options.window_to_s;
    if (!r.window_plans.empty()) {
      writeFile(staging, "spacetime.svg",
                io::renderSpaceTimeSvg(scenario.workshop.track, scenario.workshop.kinematics, r.window_plans, {}, st));
    }
    writeFile(staging, "throughput.svg", io::renderLineChart(throughputChart(r, args.hours)));

    std::printf("simulate: %s, %zu robots, %.2f h, seed %llu, dispatcher %s, %s\n", scenario.workshop.name.c_str(),
                r.metrics.robots, args.hours, static_cast<unsigned long long>(args.seed), args.dispatcher.c_str(),
                args.tasks.empty() ? ("Poisson notifications at " + std::to_string(args.rate_per_hour) + " per hour").c_str()
                                   : ("notifications of " + args.tasks).c_str());
    std::printf("%s", sim::metricsTable(r.metrics).c_str());
    for (std::size_t i = 0; i < r.violations.size() && i < 10; ++i) {
      std::printf("safety: %s\n", r.violations[i].describe(scenario.workshop.track).c_str());
    }
    for (const std::string& p : r.invalid_plans) std::printf("validator: %s\n", p.c_str());
    std::vector<fs::path> written;
    for (const auto& entry : fs::directory_iterator(staging)) written.push_back(entry.path());
    std::sort(written.begin(), written.end());
    for (const fs::path& file : written) {
      const fs::path target = fs::path(args.out) / file.filename();
      fs::rename(file, target);
      std::printf("wrote %s\n", target.string().c_str());
    }
    fs::remove_all(staging);
    exitCode() = r.metrics.safety_violations == 0 && r.metrics.deliveries_lost == 0 && r.metrics.invalid_plans == 0 ? 0 : 3;
  } catch (...) {
    fs::remove_all(staging);
    throw;
  }
}

}  // namespace

void registerSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Run the discrete-event fleet simulator (dispatcher, session, motion, faults, safety check) and print "
      "its metrics; exit 3 on a safety violation or a lost delivery");
  command->add_option("--config", args->config, "workshop YAML file")->required()->check(CLI::ExistingFile);
  auto* work = command->add_option_group("work", "where the notifications come from");
  work->add_option("--tasks", args->tasks, "tasks YAML file (docs/dispatcher.md)")->check(CLI::ExistingFile);
  work->add_option("--rate", args->rate_per_hour, "Poisson notifications per hour to the workstations")
      ->check(CLI::PositiveNumber);
  work->require_option(1);
  command->add_option("--robots", args->robots, "fleet size (the tasks file's robots first)")
      ->required()
      ->check(CLI::PositiveNumber);
  command->add_option("--hours", args->hours, "simulated hours")->required()->check(CLI::PositiveNumber);
  command->add_option("--faults", args->faults, "MTBF,MTTR in seconds (exponential breakdowns and repairs)")
      ->check(pairOf("MTBF,MTTR", 2));
  command->add_option("--delays", args->delays, "PER_HOUR[,MEAN_S]: random station delays per robot and hour")
      ->check(pairOf("PER_HOUR[,MEAN_S]", 1));
  command->add_option("--faults-until", args->faults_until_s,
                      "random breakdowns and delays begin only before this simulated second (default: all run long)")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--speed-noise", args->speed_noise, "relative speed noise σ, [0, 0.5]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  command->add_option("--dispatcher", args->dispatcher, "regret (insertion + local search) or greedy (the baseline)")
      ->capture_default_str()
      ->check(CLI::IsMember({"regret", "greedy"}));
  command->add_option("--horizon", args->horizon_s, "rolling planning window of the session, s (for large fleets)")
      ->check(CLI::PositiveNumber);
  command->add_option("--late-tolerance", args->late_tolerance_s,
                      "the session's late tolerance, s (overrides the workshop's session: section)")
      ->check(CLI::PositiveNumber);
  command->add_option("--window", args->window, "T0,T1: the window of spacetime.svg, s (default 0,600)")
      ->check(pairOf("T0,T1", 1));
  command->add_flag("--validate", args->validate,
                    "put every plan the session makes through the independent validator (slower; exit 3 on an invalid one)");
  command->add_flag("--no-pass-order", args->no_pass_order,
                    "robots drive their plans without keeping the station pass order (by default a robot holds at a "
                    "zone's edge until the robot planned there before it has left)");
  command->add_option("--seed", args->seed, "the seed: the same seed gives the same trace")->required();
  command->add_option("--out", args->out, "output directory (trace.jsonl, spacetime.svg, throughput.svg)")->required();
  command->callback([args]() { runSimulate(*args); });
}

}  // namespace rail_planner::cli
