#include "sweep_command.hpp"

#include <deal.II/base/parameter_handler.h>
#include <fcntl.h>
#include <mpi.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <csignal>
#include <ctime>
#include <optional>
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
#include "io/output_lock.hpp"
#include "dem/io/scene_prm.hpp"
#include "io/parameter_override.hpp"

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
                      "A scene entry to vary, 'Section/Entry' (empty: unused); several entries that vary "
                      "together are separated by '|'.");
    prm.declare_entry("Values " + std::to_string(k), "", Anything(),
                      "Its values, separated by ','; runs take every combination of the axes. For linked "
                      "entries each value is a tuple separated by '|', one item per entry.");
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

// One axis of the study: entries that vary together (usually one), and the tuples
// of their values, one item per entry.
struct Axis {
  std::vector<std::string> entries;
  std::vector<std::vector<std::string>> values;
};

struct Sweep {
  fs::path scene;
  int jobs = 0;
  std::vector<std::string> common;  // "Section/Entry=value"
  std::vector<Axis> axes;
};

struct RunSpec {
  std::string name;
  std::vector<std::string> values;  // one per entry of every axis, in order
  std::vector<std::string> overrides;
};

Axis read_axis(const fs::path& path, int k, const std::string& entry, const std::string& values) {
  const std::string where = path.string() + ": 'Parameter " + std::to_string(k) + "'";
  Axis axis;
  axis.entries = split(entry, '|');
  for (const std::string& tuple : split(values, ',')) {
    std::vector<std::string> items = split(tuple, '|');
    if (items.size() != axis.entries.size())
      throw io::InputError(where + " links " + std::to_string(axis.entries.size()) + " entries, but the value '" +
                           tuple + "' of 'Values " + std::to_string(k) + "' has " + std::to_string(items.size()) +
                           " items (separate them by '|')");
    axis.values.push_back(std::move(items));
  }
  return axis;
}

// `overrides` are the command line's 'Sweep/Entry=value': they replace the file's.
Sweep read_sweep(const fs::path& path, const std::vector<io::Override>& overrides) {
  dealii::ParameterHandler prm;
  declare(prm);
  io::parse_parameters(prm, io::read_parameter_file(path, "sweep file"), path.string());
  io::apply_overrides(prm, overrides);
  Sweep s;
  prm.enter_subsection("Sweep");
  const std::string scene = prm.get("Scene");
  if (scene.empty()) throw io::InputError(path.string() + ": 'Scene' is empty; name the scene file of the runs");
  s.scene = path.parent_path() / scene;
  s.jobs = prm.get_integer("Jobs");
  s.common = split(prm.get("Common overrides"), ';');
  for (int k = 1; k <= max_parameters; ++k) {
    const std::string entry = trim(prm.get("Parameter " + std::to_string(k)));
    const std::string values = trim(prm.get("Values " + std::to_string(k)));
    if (entry.empty() && values.empty()) continue;
    if (entry.empty() || values.empty())
      throw io::InputError(path.string() + ": 'Parameter " + std::to_string(k) + "' and 'Values " + std::to_string(k) +
                           "' must be given together");
    s.axes.push_back(read_axis(path, k, entry, values));
  }
  prm.leave_subsection();
  return s;
}

// The most runs one sweep takes: each is a gouge dem run of minutes to hours, and every
// combination is built and validated before the first starts (a 3000 x 3000 sweep took
// the memory in building its 9 million combinations).
constexpr double max_runs = 100000;

std::vector<RunSpec> combinations(const fs::path& path, const Sweep& s) {
  double count = 1;
  std::string sizes;
  for (const Axis& axis : s.axes) {
    count *= static_cast<double>(axis.values.size());
    sizes += (sizes.empty() ? "" : " x ") + std::to_string(axis.values.size());
  }
  if (count > max_runs) {
    std::ostringstream text;
    text << path.string() << ": the axes' values (" << sizes << ") make " << count << " runs, more than the "
         << max_runs << " one sweep takes; split it into several sweeps, each with its own --output";
    throw io::InputError(text.str());
  }
  std::vector<RunSpec> runs{RunSpec{}};
  for (const Axis& axis : s.axes) {
    std::vector<RunSpec> next;
    for (const RunSpec& r : runs)
      for (const std::vector<std::string>& tuple : axis.values) {
        RunSpec n = r;
        for (std::size_t e = 0; e < axis.entries.size(); ++e) {
          n.values.push_back(tuple[e]);
          n.overrides.push_back(axis.entries[e] + "=" + tuple[e]);
        }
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

// Starts `gouge dem` for one run with its output in DIR/log.txt; returns the pid. The
// child dies with the sweep (SIGTERM when its parent ends, however it ends) and gets
// back the signal mask `mask` the sweep had before it blocked its own.
pid_t start(const RunSpec& run, const fs::path& scene, const fs::path& dir, const sigset_t& mask) {
  fs::create_directories(dir);
  std::vector<std::string> args{"/proc/self/exe", "dem", scene.string(), "--output", dir.string(), "--resume"};
  for (const std::string& o : run.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "log.txt").string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start the run in " + dir.string() + ": " + std::strerror(errno));
  if (pid == 0) {
    // The child, until exec: async-signal-safe calls only. A parent that died before
    // prctl took effect is seen as a changed parent pid.
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(exit_failed);
    ::sigprocmask(SIG_SETMASK, &mask, nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(1, 2) < 0) ::_exit(exit_failed);
    ::execv("/proc/self/exe", argv.data());
    ::_exit(exit_failed);
  }
  return pid;
}

void write_summary(const fs::path& out, const Sweep& sweep, const std::vector<RunSpec>& runs) {
  // A figure the run does not have (rolling without rotation) is written as nan.
  const char* figures[] = {"mu_s",
                           "mu_s_err",
                           "mu_h",
                           "mu_h_err",
                           "energy_residual",
                           "critical_state_start_strain",
                           "mean_abs_rolling",
                           "mean_abs_dislocation",
                           "mean_abs_sliding",
                           "mean_abs_rigid_body"};
  std::ostringstream csv;
  csv << "run";
  std::vector<std::string> entries;
  for (const Axis& axis : sweep.axes) entries.insert(entries.end(), axis.entries.begin(), axis.entries.end());
  for (const std::string& e : entries) csv << ",\"" << e << "\"";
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
      for (std::size_t k = 0; k < std::size(figures); ++k)
        if (s.has_attribute(figures[k])) values[k] = s.attribute_double(figures[k]);
      steps = static_cast<double>(s.attribute_int("steps"));
    }
    for (std::size_t k = 0; k < std::size(figures); ++k) {
      csv << "," << values[k];
      columns[figures[k]].push_back(values[k]);
    }
    columns["steps"].push_back(steps);
    csv << "," << steps << "\n";
  }
  io::write_text_atomically(out / "summary.csv", csv.str());
  io::write_hdf5_atomically(out / "summary.h5", "gouge-sweep-summary 1", [&](const io::Hdf5Object& file) {
    const auto table = file.create_group("table");
    for (const auto& [name, column] : columns) table.write(name, column);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto g = file.create_group("runs/" + runs[k].name);
      g.set_attribute("status", statuses[k]);
      for (std::size_t e = 0; e < entries.size(); ++e) g.set_attribute(entries[e], runs[k].values[e]);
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

CommandLine command_line(fs::path& output, int& jobs, std::vector<std::string>& sets, bool& print_parameters) {
  CommandLine c;
  c.name = "sweep";
  c.synopsis = {"SWEEP.prm [--output DIR] [--jobs N] [--set S/E=V ...]", "--print-parameters"};
  c.description =
      "Runs every combination of the values in SWEEP.prm as an independent `gouge dem` run\n"
      "in DIR/run_NNNN (default DIR: the sweep file's name without .prm), N at a time\n"
      "(default: the sweep's Jobs, 0 = all cores). Finished runs are skipped, unfinished\n"
      "ones resume from their checkpoint. Under `mpirun -np K` run k goes to rank k mod K.\n"
      "Writes DIR/summary.csv and DIR/summary.h5 (mu_s, mu_h and their errors per run; a run\n"
      "whose energy audit failed keeps its figures beside its status 'unreliable: ...').\n"
      "--set 'Sweep/Entry=value' replaces an entry of the sweep file (e.g. 'Sweep/Values 3=1'\n"
      "for one seed); any other --set is added to the Common overrides of every run.";
  c.positional = "sweep file";
  c.options = {
      {"--output", "DIR", "output folder", [&output](const std::string& v) { output = v; }},
      {"--jobs", "N", "runs at a time on this machine, 1 to 4096",
       [&jobs](const std::string& v) { jobs = static_cast<int>(parse_integer("--jobs", v, 1, 4096)); }},
  };
  add_set(c, sets);
  add_print_parameters(c, print_parameters);
  return c;
}

int sweep(const fs::path& file, fs::path output, int jobs, const std::vector<std::string>& sets, int argc, char** argv);

}  // namespace

int sweep_main(int argc, char** argv) {
  fs::path output;
  int jobs = -1;
  std::vector<std::string> sets;
  bool print_parameters = false;
  CommandLine c = command_line(output, jobs, sets, print_parameters);
  return run_main(
      c, argc, argv, print_parameters,
      [] {
        dealii::ParameterHandler prm;
        declare(prm);
        prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      },
      [&](const std::string& file) { return sweep(file, output, jobs, sets, argc, argv); }, std::cout, std::cerr);
}

namespace {

int sweep(const fs::path& file, fs::path output, int jobs, const std::vector<std::string>& sets, int argc,
          char** argv) {
  std::vector<std::string> sweep_sets, common_sets;
  for (const std::string& set : sets) (set.starts_with("Sweep/") ? sweep_sets : common_sets).push_back(set);
  Sweep sweep = read_sweep(file, io::parse_overrides(sweep_sets));
  sweep.common.insert(sweep.common.end(), common_sets.begin(), common_sets.end());
  const std::vector<RunSpec> runs = combinations(file, sweep);
  // Every combination must make a valid scene before any run starts.
  for (const RunSpec& r : runs) io::read_scene(sweep.scene, io::parse_overrides(r.overrides));
  if (output.empty()) output = file.parent_path() / file.stem();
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
  // One sweep per folder: rank 0 holds its lock, and a refusal stops every rank.
  std::optional<io::OutputLock> lock;
  std::string refusal;
  if (rank == 0) {
    try {
      lock.emplace(output);
    } catch (const io::InputError& e) {
      refusal = e.what();
    }
  }
  int refused = refusal.empty() ? 0 : 1;
  if (parallel) MPI_Bcast(&refused, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (refused) {
    if (parallel) MPI_Finalize();
    if (rank == 0) throw io::InputError(refusal);
    return exit_bad_input;
  }

  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (static_cast<int>(k % static_cast<std::size_t>(size)) == rank) mine.push_back(k);
  std::printf("gouge sweep: %zu runs in %s, %zu here (rank %d of %d), %d at a time\n", runs.size(), output.c_str(),
              mine.size(), rank, size, jobs);

  // SIGTERM and SIGINT go to the runs, which are then waited for; they wait here, with
  // the runs' ends (SIGCHLD), so that none is missed between two checks.
  sigset_t waited, previous;
  sigemptyset(&waited);
  for (const int sig : {SIGTERM, SIGINT, SIGCHLD}) sigaddset(&waited, sig);
  sigprocmask(SIG_BLOCK, &waited, &previous);
  int stop_signal = 0;
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, failed = 0, stopped = 0;
  auto reap = [&] {
    int status = 0;
    pid_t pid = 0;
    while ((pid = waitpid(-1, &status, WNOHANG)) == 0) {
      siginfo_t info;
      const timespec second{1, 0};
      const int sig = sigtimedwait(&waited, &info, &second);
      if ((sig == SIGTERM || sig == SIGINT) && stop_signal == 0) {
        stop_signal = sig;
        std::printf("gouge sweep: %s: stopping %zu run(s); the same command resumes them\n", strsignal(sig),
                    running.size());
        std::fflush(stdout);
        for (const auto& [child, index] : running) ::kill(child, sig);
      }
    }
    if (pid < 0) {  // no child left to wait for (none can be missed: every run is ours)
      running.clear();
      return;
    }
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
    while (stop_signal == 0 && next < mine.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t k = mine[next++];
      const fs::path dir = output / runs[k].name;
      const std::string status = run_status(dir);
      if (has_figures(status)) {
        std::printf("gouge sweep: %s already %s\n", runs[k].name.c_str(),
                    status == "finished" ? "finished" : "ended unreliable");
        continue;
      }
      running[start(runs[k], fs::absolute(sweep.scene), dir, previous)] = k;
      std::printf("gouge sweep: %s started:", runs[k].name.c_str());
      for (const std::string& o : runs[k].overrides) std::printf(" %s", o.c_str());
      std::printf("\n");
      std::fflush(stdout);
    }
    if (!running.empty()) reap();
    if (stop_signal != 0 && running.empty()) break;
  }
  sigprocmask(SIG_SETMASK, &previous, nullptr);
  if (parallel) MPI_Barrier(MPI_COMM_WORLD);
  if (rank == 0) {
    write_summary(output, sweep, runs);
    std::printf("gouge sweep: summary in %s and %s\n", (output / "summary.csv").c_str(),
                (output / "summary.h5").c_str());
  }
  if (parallel) MPI_Finalize();
  if (stop_signal != 0) {  // ended by the signal, as a process without a handler would be
    lock.reset();
    std::fflush(stdout);
    std::signal(stop_signal, SIG_DFL);
    std::raise(stop_signal);
  }
  return failed > 0 ? exit_failed : stopped > 0 ? exit_stopped : exit_done;
}

}  // namespace
}  // namespace gouge::apps
