#include "app/sweep.hpp"

#include "app/case_types.hpp"

#include "core/error.hpp"
#include "io/plot.hpp"
#include "io/progress.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

namespace granula {

namespace {

std::filesystem::path selfExecutable() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return "granula";
    buf[n] = 0;
    return buf;
}

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::vector<std::string> runArguments(const Study& st, const StudyRun& run,
                                      const std::filesystem::path& dir, int threads) {
    std::vector<std::string> a = {"run",        st.baseCase.string(), "-o",
                                  dir.string(), "--threads",          std::to_string(threads)};
    if (std::filesystem::exists(dir / "checkpoint.bin")) a.push_back("--restart");
    for (const auto& s : run.overrides()) a.push_back("--set"), a.push_back(s);
    return a;
}

// The exit status of `granula run` that stopped on the blow-up check (main.cpp).
constexpr int kBlowUpStatus = 3;

// The run's solver.cfl, from its resolved case.toml; none where the case has no such key or
// the file does not read.
std::optional<double> runCfl(const std::filesystem::path& dir) {
    try {
        Schema schema;
        const auto [type, c] = readCaseFile(dir / "case.toml", {}, schema);
        if (!schema.find("solver.cfl")) return std::nullopt;
        return c.real("solver.cfl");
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

// The last blow-up message in a run's log, or "".
std::string lastBlowUp(const std::filesystem::path& log) {
    std::ifstream in(log);
    std::string line, last;
    while (std::getline(in, line))
        if (line.find("blow-up at fluid step") != std::string::npos) last = line;
    return last;
}

// The --set for a second try of a run that blew up, or none. A blow-up repeats to the bit from
// the same checkpoint: the second try takes a smaller step, which the restart writes into the
// run's case.toml, so a later resume keeps it (the 3 sigma0 study run went on this way with
// 0.3 -> 0.2). Where the fluid's CFL number tripped the check, and where an overlap did: the
// overlaps that stop drying runs come from the flow throwing the wet granule against a wall
// (the 10 sigma0, omega 0 study run hit the x- wall at 0.15 m/s with 14 % of its liquid left),
// and a smaller fluid step, which bounds the kick the flow and the particles' reaction give,
// took that run past the point where it had stopped. Not where the study sets solver.cfl
// itself: its --set would undo the change on the next resume, or the run would not be the one
// it names.
std::optional<std::string> retryWithSmallerStep(const StudyRun& run,
                                                const std::filesystem::path& dir) {
    const auto cfl = runCfl(dir);
    const std::string blowUp = lastBlowUp(dir / "log.txt");
    const char* check = blowUp.find("(CFL ") != std::string::npos                ? "CFL"
                        : blowUp.find("an overlap reached") != std::string::npos ? "overlap"
                                                                                 : nullptr;
    if (!cfl || !check) return std::nullopt;
    const auto sets = run.overrides();
    if (std::any_of(sets.begin(), sets.end(),
                    [](const auto& s) { return s.rfind("solver.cfl=", 0) == 0; })) {
        fmt::print("\nrun {} blew up on the {} check; not tried again, as the study sets "
                   "solver.cfl itself\n",
                   run.name, check);
        return std::nullopt;
    }
    return fmt::format("solver.cfl={:.6g}", *cfl * 2.0 / 3.0);
}

pid_t spawn(const std::filesystem::path& exe, const std::vector<std::string>& args,
            const std::filesystem::path& log) {
    const pid_t pid = fork();
    if (pid == 0) {
        const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
        std::vector<char*> argv;
        std::string e = exe.string();
        argv.push_back(e.data());
        std::vector<std::string> copy = args;
        for (auto& s : copy) argv.push_back(s.data());
        argv.push_back(nullptr);
        execv(e.c_str(), argv.data());
        _exit(127);
    }
    return pid;
}

} // namespace

// granule.json is flat (sweep.hpp): "key": number lines.
std::map<std::string, std::string> readFlatJson(const std::filesystem::path& file) {
    std::map<std::string, std::string> m;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        const auto q1 = line.find('"'), q2 = line.find('"', q1 + 1), colon = line.find(':', q2);
        if (q1 == std::string::npos || q2 == std::string::npos || colon == std::string::npos)
            continue;
        std::string v = line.substr(colon + 1);
        while (!v.empty() && (v.back() == ',' || v.back() == ' ')) v.pop_back();
        while (!v.empty() && v.front() == ' ') v.erase(v.begin());
        if (v.empty() || v.front() == '[') continue; // vectors are left out of the table
        m[line.substr(q1 + 1, q2 - q1 - 1)] = v;
    }
    return m;
}

double sweepFraction(const std::vector<SweepShare>& shares) {
    double left = 0, done = 0;
    for (const auto& s : shares) {
        const double did = s.work * std::max(0.0, s.now - s.before);
        left += s.failed ? did : s.work * (1 - s.before);
        done += did;
    }
    return left > 0 ? done / left : 0.0;
}

bool runFinished(const std::filesystem::path& runDir) {
    return std::filesystem::exists(runDir / "granule.json");
}

std::string slurmScript(const Study& st, const std::filesystem::path& dir,
                        const std::filesystem::path& granula, int threadsPerRun) {
    std::ostringstream s;
    const auto absDir = std::filesystem::absolute(dir);
    s << "#!/bin/bash\n"
      << "# granula sweep of " << st.file.string() << ": " << st.runs.size()
      << " runs, one array task each.\n"
      << "# Submit with: sbatch " << (absDir / "sweep.slurm").string() << "\n"
      << "# then gather the results with: granula sweep " << st.file.string() << " -o "
      << dir.string() << " --collect\n"
      << "#SBATCH --job-name=granula-" << st.file.stem().string() << "\n"
      << "#SBATCH --array=0-" << st.runs.size() - 1 << "\n"
      << "#SBATCH --cpus-per-task=" << threadsPerRun << "\n"
      << "#SBATCH --output=" << (absDir / "slurm-%A_%a.log").string() << "\n"
      << "set -euo pipefail\n"
      << "GRANULA=${GRANULA:-" << shellQuote(std::filesystem::absolute(granula).string()) << "}\n"
      << "case \"$SLURM_ARRAY_TASK_ID\" in\n";
    for (std::size_t i = 0; i < st.runs.size(); ++i) {
        s << "  " << i << ") run=" << shellQuote(st.runs[i].name) << "; sets=(";
        for (const auto& o : st.runs[i].overrides()) s << " --set " << shellQuote(o);
        s << " ) ;;\n";
    }
    s << "  *) echo \"no run for task $SLURM_ARRAY_TASK_ID\" >&2; exit 1 ;;\nesac\n"
      << "dir=" << shellQuote(absDir.string()) << "/$run\n"
      << "[ -f \"$dir/granule.json\" ] && { echo \"$run finished already\"; exit 0; }\n"
      << "restart=(); [ -f \"$dir/checkpoint.bin\" ] && restart=(--restart)\n"
      << "# (the ${a[@]+...} form keeps empty arrays legal under set -u in bash before 4.4)\n"
      << "exec \"$GRANULA\" run " << shellQuote(std::filesystem::absolute(st.baseCase).string())
      << " -o \"$dir\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" ${restart[@]+\"${restart[@]}\"} "
         "${sets[@]+\"${sets[@]}\"}\n";
    return s.str();
}

namespace {
bool flag(const std::map<std::string, std::string>& r, const char* key, const char* value) {
    const auto it = r.find(key);
    return it != r.end() && it->second == value;
}
bool stalled(const std::map<std::string, std::string>& r) {
    return flag(r, "stalled", "1");
}
// The granule's share of the particles (granule_particles over particles); none where either is
// absent or not a number.
std::optional<double> granuleShare(const std::map<std::string, std::string>& r) {
    const auto g = r.find("granule_particles"), n = r.find("particles");
    if (g == r.end() || n == r.end()) return std::nullopt;
    try {
        const double all = std::stod(n->second);
        return all > 0 ? std::optional<double>(std::stod(g->second) / all) : std::nullopt;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}
// A drop torn apart leaves clusters and strays over the box, and the largest is no granule of
// it (the 10 sigma0, omega_wet/omega_dry = 0.5 study run: 164 of 4687 particles). The one
// place this threshold lives: results.csv carries the verdict to the figures.
bool tornApart(const std::map<std::string, std::string>& r) {
    const auto share = granuleShare(r);
    return share && *share < 0.5;
}
bool notDryYet(const std::map<std::string, std::string>& r) {
    return flag(r, "dry", "0") && !stalled(r);
}
} // namespace

int collectStudy(const Study& st, const std::filesystem::path& dir) {
    std::vector<std::map<std::string, std::string>> results(st.runs.size());
    std::set<std::string> figures;
    std::size_t done = 0;
    for (std::size_t i = 0; i < st.runs.size(); ++i) {
        const auto rd = dir / st.runs[i].name;
        if (!runFinished(rd)) continue;
        results[i] = readFlatJson(rd / "granule.json");
        for (const auto& [k, v] : results[i]) figures.insert(k);
        ++done;
    }
    {
        std::ofstream csv(dir / "results.csv");
        csv << "run,status";
        for (const auto& k : st.keys) csv << "," << k;
        for (const auto& f : figures) csv << "," << f;
        csv << ",granule_share,torn_apart\n";
        for (std::size_t i = 0; i < st.runs.size(); ++i) {
            // A drying run that reached its end time before it was dry is not a granule yet;
            // one that stalled is, with the liquid it could not dry (coupling/drying_stall.hpp).
            csv << st.runs[i].name << ","
                << (results[i].empty()      ? "missing"
                    : stalled(results[i])   ? "stalled"
                    : notDryYet(results[i]) ? "not dry"
                                            : "done");
            for (const auto& k : st.keys) {
                std::string v;
                for (const auto& [rk, rv] : st.runs[i].values)
                    if (rk == k) v = rv;
                csv << "," << v;
            }
            for (const auto& f : figures) {
                auto it = results[i].find(f);
                csv << "," << (it == results[i].end() ? "" : it->second);
            }
            const auto share = granuleShare(results[i]);
            csv << "," << (share ? fmt::format("{:.6g}", *share) : "") << ","
                << (results[i].empty()      ? ""
                    : tornApart(results[i]) ? "1"
                                            : "0")
                << "\n";
        }
    }
    bool figs = false;
    if (st.hasPlot && done > 0) {
        const auto& p = st.plot;
        figs = plot("plot_study.py",
                    {(dir / "results.csv").string(), dir.string(), p.x,
                     fmt::format("{:.10g}", p.xReference), p.xLabel.empty() ? p.x : p.xLabel,
                     p.lines, fmt::format("{:.10g}", p.linesReference),
                     p.linesLabel.empty() ? p.lines : p.linesLabel, p.y});
    }
    // What a reader of the table must know before trusting a row's figures.
    std::size_t notDry = 0;
    auto status = [&](std::size_t i) -> std::string {
        const auto& r = results[i];
        if (r.empty()) {
            const auto rd = dir / st.runs[i].name;
            const auto log = rd / "log.txt"; // a sweep's own runs; SLURM tasks log beside it
            if (!std::filesystem::exists(log) && !std::filesystem::exists(rd / "history.csv"))
                return "not started";
            const double f = lastProgressFraction(log);
            return f > 0 ? fmt::format("unfinished ({:.0f} %)", 100 * f) : "unfinished";
        }
        const auto touch = r.find("touches_box");
        std::string s = notDryYet(r) ? "not dry" : "done";
        if (stalled(r)) {
            // Ended on a settled granule, dry, or wet only by the films on the walls, while
            // those films were still drying: not the slow stall of a wet granule.
            s = flag(r, "granule_dry", "1")       ? "stalled, the granule dry and settled,"
                : flag(r, "wall_films_left", "1") ? "stalled, only wall films left and the "
                                                    "granule settled,"
                                                  : "stalled";
            if (const auto left = r.find("liquid_left"); left != r.end()) try {
                    const double l = std::stod(left->second);
                    s += fmt::format(" with {:.2g} % of its liquid left", 100 * l);
                    // Where that liquid is: a film on the box's walls is not the granule's.
                    if (const auto w = r.find("liquid_on_walls"); w != r.end() && l > 0)
                        s += fmt::format(", {:.0f} % of it on the box's walls",
                                         100 * std::stod(w->second) / l);
                } catch (const std::exception&) {
                }
        }
        if (touch != r.end() && touch->second == "1") s += ", touches the box";
        if (tornApart(r))
            s +=
                fmt::format(", its granule only {:.2g} % of the particles", 100 * *granuleShare(r));
        return s;
    };
    std::size_t stalledRuns = 0;
    for (const auto& r : results) {
        if (notDryYet(r)) ++notDry;
        if (stalled(r)) ++stalledRuns;
    }
    // The word for one run or for several.
    auto one = [](std::size_t n, const char* singular, const char* plural) {
        return n == 1 ? singular : plural;
    };
    std::ofstream md(dir / "REPORT.md");
    md << "# " << st.title << "\n\n"
       << fmt::format("Study `{}` on base case `{}`: {} runs, {} finished{}{}.\n\n",
                      st.file.string(), st.baseCase.string(), st.runs.size(), done,
                      notDry ? fmt::format(" ({} of them not dry: {} reached {} end time first, "
                                           "and {} figures are not a granule's)",
                                           notDry, one(notDry, "it", "they"),
                                           one(notDry, "its", "their"), one(notDry, "its", "their"))
                             : std::string(),
                      stalledRuns
                          ? fmt::format(" ({} of them stalled: {} drying stopped with liquid "
                                        "left, and {} granule is measured as it stood; {} in the "
                                        "figure)",
                                        stalledRuns, one(stalledRuns, "its", "their"),
                                        one(stalledRuns, "its", "their"),
                                        one(stalledRuns, "an open marker", "open markers"))
                          : std::string());
    if (!st.runs.empty() && !st.fixed.empty()) {
        md << "Set in every run:";
        for (const auto& [k, v] : st.runs[0].values)
            if (std::find(st.fixed.begin(), st.fixed.end(), k) != st.fixed.end())
                md << " `" << k << " = " << v << "`";
        md << "\n\n";
    }
    if (figs) {
        md << "![" << st.plot.y << " versus " << st.plot.x << "](packing_density.png)\n\n"
           << "![cross-sections](cross_sections.png)\n\n";
    }
    md << "| run |";
    for (const auto& k : st.keys) md << " " << k << " |";
    md << " status | packing density (hull) | packing density (sphere) | coordination | strays "
          "|\n|---|";
    for (std::size_t k = 0; k < st.keys.size() + 5; ++k) md << "---|";
    md << "\n";
    for (std::size_t i = 0; i < st.runs.size(); ++i) {
        md << "| [" << st.runs[i].name << "](" << st.runs[i].name << "/) |";
        for (const auto& k : st.keys) {
            std::string v = "(base case)"; // a row that does not set the key
            for (const auto& [rk, rv] : st.runs[i].values)
                if (rk == k) v = rv;
            md << " " << v << " |";
        }
        auto get = [&](const char* f) {
            auto it = results[i].find(f);
            return it == results[i].end() ? std::string("—") : it->second;
        };
        md << " " << status(i) << " | " << get("packing_density_hull") << " | "
           << get("packing_density_equivalent_sphere") << " | " << get("mean_coordination") << " | "
           << get("strays") << " |\n";
    }
    fmt::print("collected {} of {} runs into {}\n", done, st.runs.size(),
               (dir / "results.csv").string());
    return done == st.runs.size() ? 0 : 1;
}

namespace {
// The --set list a study directory's runs were made with: a resume (or a job script) with
// another list would mix runs of two different studies under the same names.
void checkCommandLineSet(const Study& st, const std::filesystem::path& dir) {
    std::string now;
    for (const auto& kv : st.commandLineSet) now += kv + "\n";
    const auto file = dir / "sweep_set.txt";
    if (std::filesystem::exists(file)) {
        std::ifstream in(file);
        const std::string before((std::istreambuf_iterator<char>(in)), {});
        if (before != now)
            throw CaseError("--set", fmt::format("{} was swept with --set {}; this sweep has {}: "
                                                 "give another -o",
                                                 dir.string(), before.empty() ? "(none)" : before,
                                                 now.empty() ? "(none)" : now));
        return;
    }
    std::ofstream(file) << now;
}
} // namespace

int runSweep(const Study& st, const SweepOptions& o) {
    std::filesystem::create_directories(o.outputDir);
    const auto exe = selfExecutable();
    if (!o.collectOnly) checkCommandLineSet(st, o.outputDir);
    if (o.emitSlurm) {
        // On a cluster each task is one run on cores of its own: --threads is per run there.
        const auto script = slurmScript(st, o.outputDir, exe, o.threads > 0 ? o.threads : 2);
        std::ofstream(o.outputDir / "sweep.slurm") << script;
        fmt::print("wrote {} ({} array tasks); submit it with sbatch, then run --collect\n",
                   (o.outputDir / "sweep.slurm").string(), st.runs.size());
        return 0;
    }
    if (o.collectOnly) return collectStudy(st, o.outputDir);

    const int cores =
        o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = std::max(1, std::min(o.jobs, int(st.runs.size())));
    const int threads = std::max(1, cores / jobs);
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < st.runs.size(); ++i)
        if (!runFinished(o.outputDir / st.runs[i].name)) todo.push_back(i);
    fmt::print(
        "sweep {}: {} runs, {} finished already, {} to run, {} at a time with {} threads each\n",
        st.file.string(), st.runs.size(), st.runs.size() - todo.size(), todo.size(), jobs, threads);
    std::fflush(stdout); // before the children write

    // The line counts runs, but its per cent and ETA weigh each run by its work: at 10 sigma0
    // a run takes several times one at sigma0/10. A run resumed from its checkpoint counts only
    // what is left of it (its log says how far it had come), or the first minutes' ETA would
    // credit this sweep with what an earlier one did.
    Progress progress(double(todo.size()), "runs");
    std::vector<SweepShare> shares(todo.size());
    std::map<std::size_t, std::size_t> shareOf; // run index -> its entry in shares
    for (std::size_t k = 0; k < todo.size(); ++k) {
        const auto rd = o.outputDir / st.runs[todo[k]].name;
        shares[k].work = st.runs[todo[k]].work;
        if (std::filesystem::exists(rd / "checkpoint.bin"))
            shares[k].before = std::clamp(lastProgressFraction(rd / "log.txt"), 0.0, 0.99);
        shares[k].now = shares[k].before;
        shareOf[todo[k]] = k;
    }
    std::map<pid_t, std::size_t> running;
    // Where each run's log stood when its try started: it appends to an earlier try's, whose
    // last progress line is not this try's work (a run that failed before printing any would
    // have counted it).
    std::map<std::size_t, std::uintmax_t> logStart;
    auto logSize = [](const std::filesystem::path& f) -> std::uintmax_t {
        std::error_code ec;
        const auto n = std::filesystem::file_size(f, ec);
        return ec ? 0 : n;
    };
    std::set<std::size_t> retried; // runs given their second try in this sweep
    std::size_t next = 0, finished = 0, failed = 0;
    auto noProcess = [&](std::size_t index, const char* what) {
        ++finished, ++failed;
        shares[shareOf[index]].failed = true;
        fmt::print("\nrun {} failed: no process could be started for {}\n", st.runs[index].name,
                   what);
    };
    while (next < todo.size() || !running.empty()) {
        while (next < todo.size() && int(running.size()) < jobs) {
            const auto& run = st.runs[todo[next]];
            const auto rd = o.outputDir / run.name;
            std::filesystem::create_directories(rd);
            logStart[todo[next]] = logSize(rd / "log.txt");
            const pid_t pid = spawn(exe, runArguments(st, run, rd, threads), rd / "log.txt");
            if (pid > 0)
                running[pid] = todo[next];
            else // counted as failed; the others go on
                noProcess(todo[next], "it");
            ++next;
        }
        if (running.empty()) continue; // every start failed: on to the next runs, if any
        // Poll, so that the progress line moves while runs of many minutes are in flight: each
        // counts with the fraction its own progress line reports.
        int status = 0;
        pid_t pid = 0;
        while ((pid = waitpid(-1, &status, WNOHANG)) == 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(250));
            double done = double(finished);
            for (const auto& [child, index] : running) {
                const double f = lastProgressFraction(o.outputDir / st.runs[index].name / "log.txt",
                                                      logStart[index]);
                done += f;
                SweepShare& sh = shares[shareOf[index]];
                sh.now = std::max(sh.before, f);
            }
            progress.update(done, sweepFraction(shares),
                            fmt::format("{} running, {} failed", running.size(), failed));
        }
        if (pid < 0) break;
        const auto it = running.find(pid);
        if (it == running.end()) continue;
        const auto& run = st.runs[it->second];
        const bool ok =
            WIFEXITED(status) && WEXITSTATUS(status) == 0 && runFinished(o.outputDir / run.name);
        const auto rd = o.outputDir / run.name;
        if (!ok && o.retryBlowUps && WIFEXITED(status) && WEXITSTATUS(status) == kBlowUpStatus &&
            !retried.count(it->second))
            if (const auto set = retryWithSmallerStep(run, rd)) {
                auto args = runArguments(st, run, rd, threads);
                args.push_back("--set"), args.push_back(*set);
                fmt::print("\nrun {} blew up (see {}); trying it once more from {} with {}\n",
                           run.name, (rd / "log.txt").string(),
                           std::filesystem::exists(rd / "checkpoint.bin") ? "its last checkpoint"
                                                                          : "the start",
                           *set);
                std::fflush(stdout);
                const std::size_t index = it->second;
                retried.insert(index);
                running.erase(it);
                if (const pid_t again = spawn(exe, args, rd / "log.txt"); again > 0)
                    running[again] = index;
                else
                    noProcess(index, "its second try");
                continue;
            }
        ++finished;
        SweepShare& share = shares[shareOf[it->second]];
        if (ok) {
            share.now = 1;
        } else {
            share.failed = true;
            ++failed;
            fmt::print("\nrun {} failed (see {})\n", run.name,
                       (o.outputDir / run.name / "log.txt").string());
        }
        running.erase(it);
        progress.update(double(finished), sweepFraction(shares),
                        fmt::format("{} running, {} failed", running.size(), failed), true);
    }
    progress.finish();
    const int rc = collectStudy(st, o.outputDir);
    return failed ? 1 : rc;
}

} // namespace granula
