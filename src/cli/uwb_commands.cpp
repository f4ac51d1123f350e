// `rail_planner tdoa-experiment` (the paper's Figures 3 and 4) and
// `rail_planner locate` (TDOA CSV → fixes CSV).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli/commands.hpp"
#include "rail_planner/io/svg_plot.hpp"
#include "rail_planner/uwb/cycle_locator.hpp"
#include "rail_planner/uwb/monte_carlo.hpp"
#include "rail_planner/uwb/tdoa_csv.hpp"

namespace rail_planner::cli {
namespace {

struct ExperimentArgs {
  std::string anchors = "3..7";
  std::string sigmas = "0.1,0.2,0.3,0.4,0.5";
  int trials = 1000;
  std::uint64_t seed = 1;
  double side_m = 200.0;
  std::string out;
  bool quiet = false;
};

struct LocateArgs {
  std::string anchors;
  std::string measurements;
  std::string out;
  double window_s = 0.02;
  std::string method = "robust";
  std::optional<double> known_z_m;
  double sigma_m = 0.1;
  bool no_outlier_rejection = false;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

/// "3..7", "3,5,7" or "4".
std::vector<int> parseCounts(const std::string& text) {
  std::vector<int> counts;
  const auto dots = text.find("..");
  try {
    if (dots != std::string::npos) {
      const int first = std::stoi(text.substr(0, dots));
      const int last = std::stoi(text.substr(dots + 2));
      for (int n = first; n <= last; ++n) counts.push_back(n);
    } else {
      for (const std::string& part : splitList(text)) counts.push_back(std::stoi(part));
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("--anchors: expected a range like 3..7 or a list like 3,4,5, got '" + text + "'");
  }
  if (counts.empty()) throw std::invalid_argument("--anchors: no anchor counts in '" + text + "'");
  for (int n : counts) {
    if (n < 3 || n > 7) throw std::invalid_argument("--anchors: counts must be within 3..7, got " + std::to_string(n));
  }
  return counts;
}

std::vector<double> parseSigmas(const std::string& text) {
  std::vector<double> sigmas;
  try {
    for (const std::string& part : splitList(text)) sigmas.push_back(std::stod(part));
  } catch (const std::exception&) {
    throw std::invalid_argument("--sigma: expected a list like 0.1,0.2, got '" + text + "'");
  }
  if (sigmas.empty()) throw std::invalid_argument("--sigma: no values");
  for (double s : sigmas) {
    if (!(s > 0.0)) throw std::invalid_argument("--sigma: values must be positive metres");
  }
  return sigmas;
}

/// A one-line progress bar on stderr.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void update(std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    constexpr int kWidth = 40;
    const double fraction = static_cast<double>(done) / static_cast<double>(total);
    const int filled = static_cast<int>(fraction * kWidth);
    std::cerr << "\r[" << std::string(static_cast<std::size_t>(filled), '=')
              << (filled < kWidth ? ">" : "") << std::string(static_cast<std::size_t>(std::max(0, kWidth - filled - 1)), ' ')
              << "] " << std::setw(3) << static_cast<int>(fraction * 100.0 + 0.5) << "% (" << done << "/"
              << total << " trials)" << std::flush;
    if (done >= total) std::cerr << '\n';
  }

 private:
  bool enabled_;
};

/// Log scale when the curves span more than ~1.5 decades (plain Chan's blow-ups).
bool wantsLogScale(const std::vector<io::PlotSeries>& series) {
  double low = INFINITY;
  double high = 0.0;
  for (const auto& s : series) {
    for (double y : s.y) {
      if (y > 0.0 && std::isfinite(y)) {
        low = std::min(low, y);
        high = std::max(high, y);
      }
    }
  }
  return std::isfinite(low) && high / low > 30.0;
}

void runExperiment(const ExperimentArgs& args) {
  uwb::TdoaExperimentConfig config;
  config.anchor_counts = parseCounts(args.anchors);
  config.sigmas_m = parseSigmas(args.sigmas);
  config.trials = args.trials;
  config.seed = args.seed;
  config.side_m = args.side_m;
  std::filesystem::create_directories(args.out);
  ProgressBar bar(!args.quiet);
  const std::vector<uwb::TdoaExperimentRow> rows =
      uwb::runTdoaExperiment(config, [&](std::size_t done, std::size_t total) { bar.update(done, total); });

  const std::string csv_path = (std::filesystem::path(args.out) / "tdoa_experiment.csv").string();
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error("cannot write " + csv_path);
  csv << "anchors,sigma_m,method,rmse_m,mean_error_m,median_error_m,failures,trials\n";
  csv << std::setprecision(6);
  for (const auto& row : rows) {
    csv << row.anchors << ',' << row.sigma_m << ',' << row.method << ',' << row.rmse_m << ','
        << row.mean_error_m << ',' << row.median_error_m << ',' << row.failures << ',' << row.trials << '\n';
  }

  // rows[(anchors, method)] → one value per σ, in σ order.
  std::map<std::pair<int, std::string>, std::vector<const uwb::TdoaExperimentRow*>> curves;
  for (const auto& row : rows) curves[{row.anchors, row.method}].push_back(&row);
  const auto seriesOf = [&](int anchors, const std::string& method, bool rmse, const std::string& label) {
    io::PlotSeries series;
    series.label = label;
    for (const auto* row : curves[{anchors, method}]) {
      series.x.push_back(row->sigma_m);
      series.y.push_back(rmse ? row->rmse_m : row->mean_error_m);
    }
    return series;
  };
  std::vector<std::string> written{csv_path};
  const auto save = [&](io::LineChart chart, const std::string& name) {
    chart.log_y = wantsLogScale(chart.series);
    chart.x_label = "standard deviation of the range-difference error σ (m)";
    const std::string path = (std::filesystem::path(args.out) / name).string();
    io::saveLineChart(chart, path);
    written.push_back(path);
  };
  for (const auto& [method, title, file] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"chan", "Fig. 3(a): Chan, mean error by number of base stations", "fig3a_chan.svg"},
           {"taylor", "Fig. 3(b): Taylor, mean error by number of base stations", "fig3b_taylor.svg"},
           {"robust", "Robust solver, mean error by number of base stations", "fig3c_robust.svg"}}) {
    io::LineChart chart;
    chart.title = title;
    chart.y_label = "mean positioning error (m)";
    for (int count : config.anchor_counts) {
      chart.series.push_back(seriesOf(count, method, false, std::to_string(count) + " base stations"));
    }
    save(chart, file);
  }
  if (std::find(config.anchor_counts.begin(), config.anchor_counts.end(), 4) != config.anchor_counts.end()) {
    io::LineChart chart;
    chart.title = "Fig. 4: 4 base stations, RMSE vs the CRLB";
    chart.y_label = "RMSE (m)";
    chart.series.push_back(seriesOf(4, "chan", true, "Chan (Chan-Ho)"));
    chart.series.push_back(seriesOf(4, "taylor", true, "Taylor"));
    io::PlotSeries robust = seriesOf(4, "robust", true, "robust");
    robust.dashed = true;  // it lies on Taylor's curve
    chart.series.push_back(robust);
    io::PlotSeries bound = seriesOf(4, "crlb", true, "sqrt(CRLB)");
    bound.dashed = true;
    bound.markers = false;
    bound.colour = "#111111";
    chart.series.push_back(bound);
    save(chart, "fig4_four_anchors.svg");
  }

  std::cout << "anchors  sigma  method   rmse_m    mean_m    median_m  failures\n";
  for (const auto& row : rows) {
    std::printf("%7d  %5.2f  %-7s  %-8.4g  %-8.4g  %-8.4g  %d/%d\n", row.anchors, row.sigma_m, row.method.c_str(),
                row.rmse_m, row.mean_error_m, row.median_error_m, row.failures, row.trials);
  }
  for (const auto& path : written) std::cout << "wrote " << path << '\n';
}

void runLocate(const LocateArgs& args) {
  const auto method = uwb::solverMethodFromString(args.method);
  if (!method) throw std::invalid_argument("--method must be robust, chan or taylor, got '" + args.method + "'");
  const uwb::AnchorTable anchors = uwb::loadAnchorsCsv(args.anchors);
  const std::vector<uwb::TdoaRecord> records = uwb::loadTdoaCsv(args.measurements);
  uwb::LocateOptions options;
  options.window_s = args.window_s;
  options.sigma_pair_m = args.sigma_m;
  options.solve.method = *method;
  options.solve.known_z_m = args.known_z_m;
  options.reject_outliers = !args.no_outlier_rejection;
  const std::vector<uwb::CycleFix> fixes = uwb::locateCycles(anchors, records, options);

  std::ofstream out(args.out);
  if (!out) throw std::runtime_error("cannot write " + args.out);
  const bool truth = std::any_of(fixes.begin(), fixes.end(), [](const auto& f) { return f.truth_m.has_value(); });
  out << "t,x,y,z,status,branch,iterations,residual,measurements,rejected,consistent,sigma_x,sigma_y,sigma_z";
  if (truth) out << ",gt_x,gt_y,gt_z,error_xy,error_3d";
  out << '\n' << std::setprecision(9);
  for (const uwb::CycleFix& fix : fixes) {
    const auto& r = fix.result;
    const bool has = r.position_m.size() >= 2;
    const bool has_z = r.position_m.size() >= 3;
    out << fix.t_s << ',';
    if (has) {
      out << r.position_m[0] << ',' << r.position_m[1] << ',';
      if (has_z) out << r.position_m[2];
    } else {
      out << ",,";
    }
    out << ',' << uwb::toString(r.status) << ',' << uwb::toString(r.branch) << ',' << r.iterations << ','
        << r.residual << ',' << fix.measurements << ',' << fix.rejected << ',' << (fix.consistent ? 1 : 0);
    for (Eigen::Index d = 0; d < 3; ++d) {
      out << ',';
      if (r.covariance.rows() > d) out << std::sqrt(std::max(r.covariance(d, d), 0.0));
    }
    if (truth) {
      if (fix.truth_m) {
        const Eigen::Vector3d& g = *fix.truth_m;
        out << ',' << g[0] << ',' << g[1] << ',' << g[2] << ',';
        if (has) {
          const double dx = r.position_m[0] - g[0];
          const double dy = r.position_m[1] - g[1];
          const double dz = has_z ? r.position_m[2] - g[2] : 0.0;
          out << std::sqrt(dx * dx + dy * dy) << ',' << std::sqrt(dx * dx + dy * dy + dz * dz);
        } else {
          out << ',';
        }
      } else {
        out << ",,,,,";
      }
    }
    out << '\n';
  }
  const uwb::LocateSummary summary = uwb::summarizeFixes(fixes);
  std::cout << records.size() << " measurements, " << summary.cycles << " cycles (window " << args.window_s
            << " s), " << summary.successes << " fixes (" << args.method
            << (args.known_z_m ? ", known z" : "") << "), " << std::setprecision(3) << summary.mean_rejected
            << " rejected per cycle\n";
  if (summary.with_truth > 0) {
    std::cout << std::setprecision(4) << "RMSE against ground truth (" << summary.with_truth
              << " fixes): xy " << summary.rmse_xy_m << " m, 3-D " << summary.rmse_3d_m << " m\n";
  }
  std::cout << "wrote " << args.out << '\n';
  if (summary.successes == 0) exitCode() = 1;
}

}  // namespace

void registerUwbCommands(CLI::App& app) {
  auto experiment_args = std::make_shared<ExperimentArgs>();
  auto* experiment = app.add_subcommand(
      "tdoa-experiment", "The paper's Figures 3 and 4: Chan vs Taylor vs the CRLB on the 200 m square");
  experiment->add_option("--anchors", experiment_args->anchors, "base station counts, e.g. 3..7 or 4,5")
      ->capture_default_str();
  experiment->add_option("--sigma", experiment_args->sigmas,
                         "range-difference noise σ in metres (ERRATA 15), comma separated")
      ->capture_default_str();
  experiment->add_option("--trials", experiment_args->trials, "targets per anchor count and σ")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  experiment->add_option("--seed", experiment_args->seed, "random seed")->capture_default_str();
  experiment->add_option("--side", experiment_args->side_m, "side of the square (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  experiment->add_option("--out", experiment_args->out, "output directory (CSV and SVG plots)")->required();
  experiment->add_flag("--quiet", experiment_args->quiet, "no progress bar");
  experiment->callback([experiment_args] { runExperiment(*experiment_args); });

  auto locate_args = std::make_shared<LocateArgs>();
  auto* locate = app.add_subcommand("locate", "TDOA fixes from CSV measurements (one fix per cycle)");
  locate->add_option("--anchors", locate_args->anchors, "anchors CSV: id,x,y,z")
      ->required()
      ->check(CLI::ExistingFile);
  locate->add_option("--measurements", locate_args->measurements,
                     "TDOA CSV: t,idA,idB,range_diff (range_diff = d_B − d_A) or t_tdoa,idA,idB,tdoa_meas")
      ->required()
      ->check(CLI::ExistingFile);
  locate->add_option("--out", locate_args->out, "fixes CSV")->required();
  locate->add_option("--window", locate_args->window_s, "cycle window (s)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  locate->add_option("--method", locate_args->method, "robust, chan or taylor")
      ->check(CLI::IsMember({"robust", "chan", "taylor"}))
      ->capture_default_str();
  locate->add_option("--known-z", locate_args->known_z_m, "the tag's known height (m): solve x, y only");
  locate->add_option("--sigma", locate_args->sigma_m, "standard deviation of one pair measurement (m)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  locate->add_flag("--no-outlier-rejection", locate_args->no_outlier_rejection,
                   "keep every measurement (no separation check, no residual gating)");
  locate->callback([locate_args] { runLocate(*locate_args); });
}

}  // namespace rail_planner::cli
