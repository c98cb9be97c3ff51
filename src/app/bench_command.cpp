#include "app/bench_command.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ostream.h>

#include <ctime>
#include <sstream>

#include "app/atomic_file.hpp"
#include "app/option_values.hpp"
#include "app/scene.hpp"
#include "app/version.hpp"

namespace sslrl::app {
namespace {

using Json = nlohmann::ordered_json;

// 21.9M: three significant digits and an SI prefix, for rates spanning 1e3..1e9 per second.
std::string si(double v) {
  constexpr const char* kPrefix[] = {"", "k", "M", "G", "T"};
  int p = 0;
  while (v >= 1000.0 && p < 4) {
    v /= 1000.0;
    ++p;
  }
  return fmt::format("{:.3g}{}", v, kPrefix[p]);
}

// Benchmark cases name throughput counters after what they count ("control_steps").
std::string unit_of_counter(const std::string& name) {
  std::string unit = name;
  for (char& c : unit) {
    if (c == '_') c = ' ';
  }
  return unit + "/s";
}

std::string scaling_name(benchmark::CPUInfo::Scaling s) {
  switch (s) {
    case benchmark::CPUInfo::ENABLED:
      return "enabled";
    case benchmark::CPUInfo::DISABLED:
      return "disabled";
    default:
      return "unknown";
  }
}

// Google Benchmark reads its settings from argv only; this builds one and initialises it.
void initialize_benchmark(const BenchOptions& o, bool list_only) {
  // Google Benchmark keeps argv[0] as the executable name for its context, so it must
  // outlive the run; the flag values it copies.
  static std::string program = "sslrl bench";
  std::vector<std::string> args = {
      program,
      fmt::format("--benchmark_min_time={}", o.min_time),
      fmt::format("--benchmark_list_tests={}", list_only ? "true" : "false"),
  };
  std::vector<char*> argv;
  argv.push_back(program.data());
  for (std::size_t i = 1; i < args.size(); ++i) argv.push_back(args[i].data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(args.size());
  benchmark::Initialize(&argc, argv.data());
}

// Names of the linked cases that `filter` selects, and Google Benchmark's complaint if none.
struct Listing {
  std::vector<std::string> names;
  std::string error;
};

Listing list_cases(const BenchOptions& o, const std::string& filter) {
  // With --benchmark_list_tests, RunSpecifiedBenchmarks writes one name a line to the display
  // reporter's output stream and runs nothing.
  std::ostringstream names;
  std::ostringstream errors;
  CollectingReporter lister(names);
  lister.SetOutputStream(&names);
  lister.SetErrorStream(&errors);
  initialize_benchmark(o, true);
  benchmark::RunSpecifiedBenchmarks(&lister, filter);
  Listing listing;
  std::istringstream in(names.str());
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) listing.names.push_back(line);
  }
  listing.error = errors.str();
  while (!listing.error.empty() && listing.error.back() == '\n') listing.error.pop_back();
  return listing;
}

Json figures_to_json(const BenchFigures& f) {
  Json counters = Json::object();
  for (const auto& [k, v] : f.counters) counters[k] = v;
  Json j{{"name", f.name},
         {"run_type", f.aggregate ? "aggregate" : "iteration"},
         {"real_time_ns", f.real_time_ns},
         {"cpu_time_ns", f.cpu_time_ns},
         {"iterations", f.iterations},
         {"items_per_second", f.items_per_second},
         {"throughput", f.throughput},
         {"throughput_unit", f.throughput_unit},
         {"counters", std::move(counters)}};
  if (!f.error.empty()) j["error"] = f.error;
  return j;
}

std::string local_time_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  return fmt::format("{:%Y-%m-%dT%H:%M:%S%z}", tm);
}

}  // namespace

BenchFigures figures_of(const benchmark::BenchmarkReporter::Run& run) {
  BenchFigures f;
  f.name = run.benchmark_name();
  f.aggregate = run.run_type == benchmark::BenchmarkReporter::Run::RT_Aggregate;
  if (run.error_occurred) f.error = run.error_message.empty() ? "error" : run.error_message;
  f.iterations = static_cast<std::int64_t>(run.iterations);
  const double to_ns = 1e9 / benchmark::GetTimeUnitMultiplier(run.time_unit);
  f.real_time_ns = run.GetAdjustedRealTime() * to_ns;
  f.cpu_time_ns = run.GetAdjustedCPUTime() * to_ns;
  for (const auto& [name, counter] : run.counters) f.counters[name] = counter.value;
  if (auto it = run.counters.find("items_per_second"); it != run.counters.end()) {
    f.items_per_second = it->second.value;
  }

  // Preferred names first, then any other rate counter, then items_per_second.
  const auto is_rate = [](const benchmark::Counter& c) {
    return (c.flags & benchmark::Counter::kIsRate) != 0 &&
           (c.flags & benchmark::Counter::kInvert) == 0;
  };
  for (const char* preferred : {"control_steps", "decisions"}) {
    if (auto it = run.counters.find(preferred); it != run.counters.end() && is_rate(it->second)) {
      f.throughput = it->second.value;
      f.throughput_unit = unit_of_counter(preferred);
      return f;
    }
  }
  for (const auto& [name, counter] : run.counters) {
    if (name != "items_per_second" && name != "bytes_per_second" && is_rate(counter)) {
      f.throughput = counter.value;
      f.throughput_unit = unit_of_counter(name);
      return f;
    }
  }
  if (f.items_per_second > 0.0) {
    f.throughput = f.items_per_second;
    f.throughput_unit = run.report_label.empty() ? "items/s" : run.report_label + "/s";
  }
  return f;
}

bool CollectingReporter::ReportContext(const Context& context) {
  const benchmark::CPUInfo& cpu = context.cpu_info;
  Json load = Json::array();
  for (double l : cpu.load_avg) load.push_back(l);
  context_ = Json{{"date", local_time_iso8601()},
                  {"host_name", context.sys_info.name},
                  {"executable", Context::executable_name ? Context::executable_name : ""},
                  {"num_cpus", cpu.num_cpus},
                  {"mhz_per_cpu", cpu.cycles_per_second / 1e6},
                  {"cpu_scaling", scaling_name(cpu.scaling)},
                  {"load_avg", std::move(load)}};
  name_width_ = std::max<std::size_t>(context.name_field_width, 20);
  fmt::print(table_, "{} CPUs at {:.0f} MHz, frequency scaling {}\n", cpu.num_cpus,
             cpu.cycles_per_second / 1e6, scaling_name(cpu.scaling));
  fmt::print(table_, "{:<{}}  {:>12}  {:>12}  {}\n", "benchmark", name_width_, "iterations",
             "ns per op", "throughput");
  return true;
}

void CollectingReporter::ReportRuns(const std::vector<Run>& runs) {
  for (const Run& run : runs) {
    BenchFigures f = figures_of(run);
    if (!f.error.empty()) {
      fmt::print(table_, "{:<{}}  error: {}\n", f.name, name_width_, f.error);
    } else {
      const std::string throughput =
          f.throughput_unit.empty() ? ""
                                    : fmt::format("{} {}", si(f.throughput), f.throughput_unit);
      fmt::print(table_, "{:<{}}  {:>12}  {:>12.1f}  {}\n", f.name, name_width_, f.iterations,
                 f.real_time_ns, throughput);
    }
    table_.flush();
    figures_.push_back(std::move(f));
  }
}

CLI::App* add_bench_command(CLI::App& parent, BenchOptions& o) {
  CLI::App* bench = parent.add_subcommand(
      "bench", "Run the benchmark cases built into this binary and print their figures");
  bench->footer(
      "Runs the Google Benchmark cases linked into sslrl (simulator steps, learner decisions) "
      "and prints name, iterations, ns per operation and throughput (control steps/s, "
      "decisions/s). Exit codes: 0 ran, 1 no cases linked or a case failed, 2 bad input.");
  bench
      ->add_option("--filter", o.filter,
                   "Run only the cases whose name matches REGEX (POSIX extended; a leading '-' "
                   "runs the ones that do not match)")
      ->type_name("REGEX")
      ->capture_default_str();
  bench
      ->add_option("--json", o.json_path,
                   "Also write the figures to FILE as JSON (schema in docs/cli.md); written "
                   "whole or not at all")
      ->type_name("FILE")
      ->check([](const std::string& path) { return check_output_path(path); });
  bench
      ->add_option("--min-time", o.min_time, "Measure each case for at least S seconds of CPU time")
      ->type_name("S")
      ->capture_default_str()
      ->check([](const std::string& t) { return check_number(t, 0.001, 3600.0, "s"); });
  return bench;
}

int run_bench(const BenchOptions& o, std::ostream& out) {
  const std::string filter = o.filter.empty() ? "all" : o.filter;
  const Listing selected = list_cases(o, filter);
  if (selected.names.empty()) {
    constexpr std::string_view kBadRegex = "Could not compile benchmark re: ";
    if (const auto at = selected.error.find(kBadRegex); at != std::string::npos) {
      throw InputError(fmt::format("--filter: '{}' is not a valid regular expression: {}", filter,
                                   selected.error.substr(at + kBadRegex.size())));
    }
    const Listing all = list_cases(o, "all");
    if (all.names.empty()) {
      fmt::print(stderr,
                 "sslrl: error: no benchmark cases are linked into this binary (build "
                 "with the sslrl_bench_cases target)\n");
      return 1;
    }
    std::string names;
    for (const auto& n : all.names) names += (names.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("--filter: '{}' matches none of the {} benchmark cases: {}",
                                 filter, all.names.size(), names));
  }

  std::unique_ptr<AtomicFile> file;
  if (!o.json_path.empty()) {
    file = open_json_output(o.json_path);
    if (!file) return 1;
  }

  fmt::print(out, "running {} benchmark case{} (at least {} s each)\n", selected.names.size(),
             selected.names.size() == 1 ? "" : "s", o.min_time);
  if (build_type() != "Release") {
    fmt::print(out, "note: this is a {} build; its figures say little about a Release build\n",
               build_type());
  }
  std::ostringstream errors;
  CollectingReporter reporter(out);
  reporter.SetOutputStream(&out);
  reporter.SetErrorStream(&errors);
  initialize_benchmark(o, false);
  benchmark::RunSpecifiedBenchmarks(&reporter, filter);

  bool failed = false;
  for (const auto& f : reporter.figures()) failed = failed || !f.error.empty();

  if (file) {
    Json benchmarks = Json::array();
    for (const auto& f : reporter.figures()) benchmarks.push_back(figures_to_json(f));
    Json context = reporter.context();
    context["sslrl_version"] = version();
    context["sslrl_build_type"] = build_type();
    context["filter"] = filter;
    context["min_time_s"] = o.min_time;
    const Json doc{{"format", "sslrl.bench"},
                   {"version", 1},
                   {"benchmarks", std::move(benchmarks)},
                   {"context", std::move(context)}};
    file->stream() << doc.dump(2) << '\n';
    try {
      file->commit();
    } catch (const std::exception& e) {
      fmt::print(stderr, "sslrl: error: --json: {}\n", e.what());
      return 1;
    }
    fmt::print(out, "wrote {}\n", o.json_path);
  }
  if (failed) {
    fmt::print(stderr, "sslrl: error: some benchmark cases reported errors\n");
    return 1;
  }
  return 0;
}

}  // namespace sslrl::app
