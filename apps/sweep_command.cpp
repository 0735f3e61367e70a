#include "sweep_command.hpp"

#include <deal.II/base/parameter_handler.h>
#include <fcntl.h>
#include <mpi.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command_line.hpp"
#include "io/hdf5_file.hpp"
#include "dem/io/scene_prm.hpp"

extern char** environ;

namespace gouge::apps {
namespace {

namespace fs = std::filesystem;
constexpr int max_parameters = 6;

void declare(dealii::ParameterHandler& prm) {
  using namespace dealii::Patterns;
  prm.enter_subsection("Sweep");
  prm.declare_entry("Scene", "", Anything(), "Scene file of every run, relative to the sweep file.");
  prm.declare_entry("Jobs", "0", Integer(0), "Runs at a time on this machine; 0 takes all cores.");
  prm.declare_entry("Common overrides", "", Anything(),
                    "Overrides for every run, 'Section/Entry=value' separated by ';'.");
  for (int k = 1; k <= max_parameters; ++k) {
    prm.declare_entry("Parameter " + std::to_string(k), "", Anything(),
                      "A scene entry to vary, 'Section/Entry' (empty: unused).");
    prm.declare_entry("Values " + std::to_string(k), "", Anything(),
                      "Its values, separated by ','; runs take every combination.");
  }
  prm.leave_subsection();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep))
    if (!trim(item).empty()) out.push_back(trim(item));
  return out;
}

struct Sweep {
  fs::path scene;
  int jobs = 0;
  std::vector<std::string> common;                                     // "Section/Entry=value"
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;  // entry, values
};

struct RunSpec {
  std::string name;
  std::vector<std::string> values;  // one per axis
  std::vector<std::string> overrides;
};

Sweep read_sweep(const fs::path& path) {
  dealii::ParameterHandler prm;
  declare(prm);
  std::ifstream in(path);
  if (!in) throw io::InputError("cannot read the sweep file " + path.string());
  try {
    prm.parse_input(in, path.string());
  } catch (const std::exception& e) {
    std::string what = e.what();
    const auto at = what.find("Additional information:");
    throw io::InputError(at == std::string::npos ? what : trim(what.substr(at + 23)));
  }
  Sweep s;
  prm.enter_subsection("Sweep");
  const std::string scene = prm.get("Scene");
  if (scene.empty()) throw io::InputError(path.string() + ": 'Scene' is empty; name the scene file of the runs");
  s.scene = path.parent_path() / scene;
  s.jobs = prm.get_integer("Jobs");
  s.common = split(prm.get("Common overrides"), ';');
  for (int k = 1; k <= max_parameters; ++k) {
    const std::string entry = trim(prm.get("Parameter " + std::to_string(k)));
    const std::vector<std::string> values = split(prm.get("Values " + std::to_string(k)), ',');
    if (entry.empty() && values.empty()) continue;
    if (entry.empty() || values.empty())
      throw io::InputError(path.string() + ": 'Parameter " + std::to_string(k) + "' and 'Values " + std::to_string(k) +
                           "' must be given together");
    s.axes.push_back({entry, values});
  }
  prm.leave_subsection();
  return s;
}

std::vector<RunSpec> combinations(const Sweep& s) {
  std::vector<RunSpec> runs{RunSpec{}};
  for (const auto& [entry, values] : s.axes) {
    std::vector<RunSpec> next;
    for (const RunSpec& r : runs)
      for (const std::string& v : values) {
        RunSpec n = r;
        n.values.push_back(v);
        n.overrides.push_back(entry + "=" + v);
        next.push_back(n);
      }
    runs = std::move(next);
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "run_%04zu", k);
    runs[k].name = name;
    runs[k].overrides.insert(runs[k].overrides.begin(), s.common.begin(), s.common.end());
  }
  return runs;
}

std::string run_status(const fs::path& dir) {
  try {
    return io::open_file_read(dir / "run.h5").open_group("summary").attribute_string("status");
  } catch (const std::exception&) {
    return fs::exists(dir) ? "started" : "not started";
  }
}

// A run that ended with figures: finished, or finished with its energy audit open
// ("unreliable: ...", kept in the summary with its status so that a user sees both).
bool has_figures(const std::string& status) { return status == "finished" || status.starts_with("unreliable"); }

// Starts `gouge dem` for one run with its output in DIR/log.txt; returns the pid.
pid_t start(const RunSpec& run, const fs::path& scene, const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::string> args{"/proc/self/exe", "dem", scene.string(), "--output", dir.string(), "--resume"};
  for (const std::string& o : run.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (dir / "log.txt").string();
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start the run in " + dir.string());
  return pid;
}

void write_summary(const fs::path& out, const Sweep& sweep, const std::vector<RunSpec>& runs) {
  const char* figures[] = {"mu_s", "mu_s_err", "mu_h", "mu_h_err", "energy_residual"};
  std::ostringstream csv;
  csv << "run";
  for (const auto& axis : sweep.axes) csv << ",\"" << axis.first << "\"";
  csv << ",status";
  for (const char* f : figures) csv << "," << f;
  csv << ",steps\n";
  std::map<std::string, std::vector<double>> columns;
  std::vector<std::string> statuses;
  for (const RunSpec& r : runs) {
    const fs::path dir = out / r.name;
    const std::string status = run_status(dir);
    statuses.push_back(status);
    csv << r.name;
    for (const std::string& v : r.values) csv << "," << v;
    csv << ",\"" << status << "\"";
    std::vector<double> values(std::size(figures), std::nan(""));
    double steps = 0;
    if (has_figures(status)) {
      const auto s = io::open_file_read(dir / "run.h5").open_group("summary");
      for (std::size_t k = 0; k < std::size(figures); ++k) values[k] = s.attribute_double(figures[k]);
      steps = static_cast<double>(s.attribute_int("steps"));
    }
    for (std::size_t k = 0; k < std::size(figures); ++k) {
      csv << "," << values[k];
      columns[figures[k]].push_back(values[k]);
    }
    columns["steps"].push_back(steps);
    csv << "," << steps << "\n";
  }
  io::write_atomically(out / "summary.csv", [&](const fs::path& tmp) {
    std::ofstream f(tmp);
    f << csv.str();
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  });
  io::write_atomically(out / "summary.h5", [&](const fs::path& tmp) {
    const auto file = io::create_file(tmp);
    const auto table = file.create_group("table");
    for (const auto& [name, column] : columns) table.write(name, column);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto g = file.create_group("runs/" + runs[k].name);
      g.set_attribute("status", statuses[k]);
      for (std::size_t a = 0; a < sweep.axes.size(); ++a) g.set_attribute(sweep.axes[a].first, runs[k].values[a]);
    }
  });
}

int rank_from_environment(const char* a, const char* b) {
  const char* v = std::getenv(a);
  if (!v) v = std::getenv(b);
  int rank = -1;
  if (v) std::from_chars(v, v + std::strlen(v), rank);  // left at -1 unless it is a number
  return rank;
}

CommandLine command_line(fs::path& output, int& jobs, bool& print_parameters) {
  CommandLine c;
  c.name = "sweep";
  c.synopsis = {"SWEEP.prm [--output DIR] [--jobs N]", "--print-parameters"};
  c.description =
      "Runs every combination of the values in SWEEP.prm as an independent `gouge dem` run\n"
      "in DIR/run_NNNN (default DIR: the sweep file's name without .prm), N at a time\n"
      "(default: the sweep's Jobs, 0 = all cores). Finished runs are skipped, unfinished\n"
      "ones resume from their checkpoint. Under `mpirun -np K` run k goes to rank k mod K.\n"
      "Writes DIR/summary.csv and DIR/summary.h5 (mu_s, mu_h and their errors per run; a run\n"
      "whose energy audit failed keeps its figures beside its status 'unreliable: ...').";
  c.positional = "sweep file";
  c.options = {
      {"--output", "DIR", "output folder", [&output](const std::string& v) { output = v; }},
      {"--jobs", "N", "runs at a time on this machine, 1 to 4096",
       [&jobs](const std::string& v) { jobs = static_cast<int>(parse_integer("--jobs", v, 1, 4096)); }},
  };
  add_print_parameters(c, print_parameters);
  return c;
}

int sweep(const fs::path& file, fs::path output, int jobs, int argc, char** argv);

}  // namespace

int sweep_main(int argc, char** argv) {
  fs::path output;
  int jobs = -1;
  bool print_parameters = false;
  CommandLine c = command_line(output, jobs, print_parameters);
  return run_main(
      c, argc, argv, print_parameters,
      [] {
        dealii::ParameterHandler prm;
        declare(prm);
        prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      },
      [&](const std::string& file) { return sweep(file, output, jobs, argc, argv); }, std::cout, std::cerr);
}

namespace {

int sweep(const fs::path& file, fs::path output, int jobs, int argc, char** argv) {
  Sweep sweep;
  std::vector<RunSpec> runs;
  sweep = read_sweep(file);
  runs = combinations(sweep);
  // Every combination must make a valid scene before any run starts.
  for (const RunSpec& r : runs) io::read_scene(sweep.scene, io::parse_overrides(r.overrides));
  if (output.empty()) output = file.parent_path() / file.stem();
  fs::create_directories(output);
  if (jobs < 0)
    jobs = sweep.jobs > 0 ? sweep.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // Under mpirun the runs are dealt out over the ranks.
  const int env_size = rank_from_environment("OMPI_COMM_WORLD_SIZE", "PMI_SIZE");
  const bool parallel = env_size > 1;
  int rank = 0, size = 1;
  if (parallel) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }

  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(size)) == rank) mine.push_back(k);
  std::printf("gouge sweep: %zu runs in %s, %zu here (rank %d of %d), %d at a time\n", runs.size(), output.c_str(),
              mine.size(), rank, size, jobs);

  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, failed = 0, stopped = 0;
  auto reap = [&] {
    int status = 0;
    const pid_t pid = wait(&status);
    if (pid <= 0) return;
    const std::size_t k = running.at(pid);
    running.erase(pid);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    // exit_stopped: unstable or unreliable, with the diagnosis in its status.
    const bool halted = WIFEXITED(status) && WEXITSTATUS(status) == exit_stopped;
    if (halted)
      ++stopped;
    else if (!ok)
      ++failed;
    std::printf("gouge sweep: %s %s (%s)\n", runs[k].name.c_str(),
                ok       ? "done"
                : halted ? "stopped"
                         : "FAILED",
                run_status(output / runs[k].name).c_str());
    std::fflush(stdout);
  };
  while (next < mine.size() || !running.empty()) {
    while (next < mine.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t k = mine[next++];
      const fs::path dir = output / runs[k].name;
      const std::string status = run_status(dir);
      if (has_figures(status)) {
        std::printf("gouge sweep: %s already %s\n", runs[k].name.c_str(),
                    status == "finished" ? "finished" : "ended unreliable");
        continue;
      }
      running[start(runs[k], fs::absolute(sweep.scene), dir)] = k;
      std::printf("gouge sweep: %s started:", runs[k].name.c_str());
      for (const std::string& o : runs[k].overrides) std::printf(" %s", o.c_str());
      std::printf("\n");
      std::fflush(stdout);
    }
    if (!running.empty()) reap();
  }
  if (parallel) MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
    write_summary(output, sweep, runs);
    std::printf("gouge sweep: summary in %s and %s\n", (output / "summary.csv").c_str(),
                (output / "summary.h5").c_str());
  }
  if (parallel) MPI_Finalize();
  return failed > 0 ? exit_failed : stopped > 0 ? exit_stopped : exit_done;
}

}  // namespace
}  // namespace gouge::apps
