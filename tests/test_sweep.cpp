// The sweep's progress reads how far each run in flight has come from the run's own log,
// with the parser that lives beside the line's writer (io/progress).
#include "app/analyze.hpp"
#include "app/study.hpp"
#include "app/sweep.hpp"
#include "io/progress.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace granula;

namespace {
std::filesystem::path writeLog(const std::string& name, const std::string& text) {
    const auto file = std::filesystem::temp_directory_path() / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
}
} // namespace

TEST(SweepProgress, TheLastProgressLineOfARunsLogCounts) {
    // A log written to a file (one line per report) after the run's header lines.
    const auto file = writeLog("granula_test_sweep_log.txt",
                               "granula 0.1.0: case.toml -> out (1 threads)\n"
                               "drop: 0.0005 m in a 30 x 30 x 30 grid\n"
                               "t = 1.0719e-01 s   24.0 %  liquid  76.0 %  fluid steps/s 13.2  "
                               "elapsed 2m26s  ETA 7m42s\n"
                               "t = 2.9777e-01 s   62.7 %  liquid  37.3 %  fluid steps/s 7.89  "
                               "elapsed 11m54s  ETA 7m04s\n");
    EXPECT_NEAR(lastProgressFraction(file), 0.627, 1e-12);
    // A terminal's line rewrites itself with carriage returns; the last one counts.
    const auto tty =
        writeLog("granula_test_sweep_tty.txt",
                 "header\n\rt = 1.0e-02 s    5.0 %  liquid 95.0 %  elapsed 1s  ETA 19s\r"
                 "t = 2.0e-02 s   10.5 %  liquid 89.5 %  elapsed 2s  ETA 17s");
    EXPECT_NEAR(lastProgressFraction(tty), 0.105, 1e-12);
    // No progress line yet, or no log at all: nothing done.
    EXPECT_EQ(lastProgressFraction(writeLog("granula_test_sweep_empty.txt", "granula 0.1.0\n")),
              0.0);
    EXPECT_EQ(lastProgressFraction(std::filesystem::temp_directory_path() / "granula_no_such_log"),
              0.0);
    // Only the tail is read: a long log with the progress line at its end.
    const auto longLog =
        writeLog("granula_test_sweep_long.txt",
                 std::string(100000, 'x') + "\nt = 3.0e-01 s  100.0 %  done  elapsed 9s  ETA 0s\n");
    EXPECT_EQ(lastProgressFraction(longLog), 1.0);
    // The 4 KiB tail starting inside a progress line: the fragment's "liquid  37.3 %" is not
    // the run's fraction, and no whole line follows.
    const std::string line =
        "t = 2.0e-01 s   20.0 %  liquid  37.3 %  fluid steps/s 7.89  elapsed 1s  ETA 9s\n";
    const std::size_t cut = line.find("  liquid");
    const std::string pad(4096 - (line.size() - cut), 'w');
    const auto cutLog =
        writeLog("granula_test_sweep_cut.txt", std::string(5000, 'h') + "\n" + line + pad);
    EXPECT_EQ(lastProgressFraction(cutLog), 0.0);
    // A try appended to an earlier try's log: only what it wrote past `after` counts, nothing
    // until its first progress line there.
    const std::string earlier = "granula 0.1.0\nt = 1.0e-01 s   40.0 %  liquid 60.0 %  elapsed "
                                "9s  ETA 14s\nblow-up at fluid step 12\n";
    const auto appended = writeLog("granula_test_sweep_appended.txt", earlier + "granula 0.1.0\n");
    EXPECT_NEAR(lastProgressFraction(appended), 0.4, 1e-12);
    EXPECT_EQ(lastProgressFraction(appended, earlier.size()), 0.0);
    const auto more =
        writeLog("granula_test_sweep_appended.txt",
                 earlier + "t = 1.1e-01 s   41.0 %  liquid 59.0 %  elapsed 1s  ETA 2s\n");
    EXPECT_NEAR(lastProgressFraction(more, earlier.size()), 0.41, 1e-12);
    EXPECT_EQ(lastProgressFraction(more, 1u << 20), 0.0); // past the end
    for (const auto* f : {&file, &tty, &longLog, &cutLog, &appended}) std::filesystem::remove(*f);
}

// The parser reads what the writer writes: a change to one shows here.
TEST(SweepProgress, TheParserReadsTheLinesProgressWrites) {
    for (double f : {0.0, 0.004, 0.25, 0.627, 0.999, 1.0}) {
        const std::string line =
            progressLine("t = 1.2345e-01 s", f, "liquid  37.3 %  fluid steps/s 7.89", 714, 424);
        EXPECT_NEAR(progressFractionOf(line), f, 0.0005 + 1e-12) << line;
    }
    EXPECT_LT(progressFractionOf("drop: 0.0005 m in a 30 x 30 x 30 grid"), 0.0);
    EXPECT_LT(progressFractionOf("liquid 50 % left"), 0.0); // no elapsed: not a progress line
}

// A run restarted at 71 % that has done 1 % more in 3 minutes has 29 % left: 87 minutes at that
// pace, not the 1m13s that extrapolating the run's whole 72 % over this process's 3 minutes gives.
TEST(Progress, EtaOfARestartedRunCountsOnlyThisProcess) {
    EXPECT_DOUBLE_EQ(progressEta(180, 0.25), 540); // fresh: 25 % in 3 min, 9 min left
    EXPECT_NEAR(progressEta(180, 0.72, 0.71), 180 * 0.28 / 0.01, 1e-6);
    EXPECT_LT(progressEta(180, 0.71, 0.71), 0.0); // nothing done since the restart yet
    EXPECT_LT(progressEta(0, 0.0), 0.0);
    EXPECT_EQ(formatDuration(progressEta(10, 0.5, 0.6)), "--");
}

// A study weighs its runs' progress by their work: in the paper's study the capillary step
// shrinks as sigma^-1/2, so a run at 10 sigma0 weighs about six times one at sigma0/10 (the
// fluid's share grows tenfold, the DEM's stays), and the wet cohesion changes nothing. A DEM
// study, whose case type gives no estimate, weighs every run 1.
TEST(SweepProgress, RunsAreWeighedByTheirWork) {
    const std::string cases = std::string(GRANULA_SOURCE_DIR) + "/cases/";
    const Study st = readStudy(cases + "study_surface_tension.toml");
    ASSERT_EQ(st.runs.size(), 20u);
    auto work = [&](const std::string& sigma, const std::string& wet) {
        for (const auto& run : st.runs)
            if (run.name == "surface_tension-" + sigma + "__cohesion_wet-" + wet) return run.work;
        ADD_FAILURE() << "no run " << sigma << ", " << wet;
        return 0.0;
    };
    const char* sigmas[] = {"0.000707", "0.0023567", "0.00707", "0.02121", "0.0707"};
    for (int s = 0; s + 1 < 5; ++s) EXPECT_LT(work(sigmas[s], "0.0"), work(sigmas[s + 1], "0.0"));
    const double ratio = work("0.0707", "0.0") / work("0.000707", "0.0");
    EXPECT_GT(ratio, 4.0);
    EXPECT_LT(ratio, 8.0);
    EXPECT_EQ(work("0.00707", "0.0"), work("0.00707", "150000.0"));
    for (const auto& run : readStudy(cases + "study_quick_dem.toml").runs) EXPECT_EQ(run.work, 1.0);
}

// A vector axis names its runs by its numbers as written, each run's value as TOML the case
// reads back (before, an array's text came from toml++'s printer: "__2.0000000000000002e-05__").
TEST(Study, AVectorAxisGivesShortRunNamesAndValuesTheCaseReads) {
    const auto dir = std::filesystem::temp_directory_path() / "granula_vector_axis";
    std::filesystem::create_directories(dir);
    const std::string base = std::string(GRANULA_SOURCE_DIR) + "/tests/cases/tiny_drop.toml";
    std::ofstream(dir / "study.toml") << "[study]\nbase = \"" << base
                                      << "\"\n[axes]\n\"drop.centre\" = [[6.0000000000000002e-05, "
                                         "8e-5, 8e-5], [8e-5, 8e-5, 8e-5]]\n";
    const Study st = readStudy(dir / "study.toml");
    ASSERT_EQ(st.runs.size(), 2u);
    EXPECT_EQ(st.runs[0].name, "centre-6e-05_8e-05_8e-05");
    EXPECT_EQ(st.runs[1].name, "centre-8e-05_8e-05_8e-05");
    ASSERT_EQ(st.runs[0].values.size(), 1u);
    EXPECT_EQ(st.runs[0].values[0].second, "[6e-05, 8e-05, 8e-05]");
    EXPECT_EQ(st.runs[0].overrides(),
              std::vector<std::string>{"drop.centre=[6e-05, 8e-05, 8e-05]"});
    std::filesystem::remove_all(dir);
}

// The sweep's fraction: runs weighed by their work, a resumed run only for what was left of it.
TEST(SweepProgress, ResumedRunsCountWhatWasLeftOfThem) {
    // Two fresh runs, the second three times the work: the first done is a quarter.
    EXPECT_DOUBLE_EQ(sweepFraction({{1, 0, 1}, {3, 0, 0}}), 0.25);
    EXPECT_DOUBLE_EQ(sweepFraction({{1, 0, 1}, {3, 0, 0.5}}), 0.625);
    // A run resumed at 80 % that has just restarted: nothing done yet (not 80 %), and when it
    // finishes, all of what was left of it.
    EXPECT_DOUBLE_EQ(sweepFraction({{2, 0.8, 0.8}, {1, 0, 0}}), 0.0);
    EXPECT_DOUBLE_EQ(sweepFraction({{2, 0.8, 1.0}, {1, 0, 0}}), 0.4 / 1.4);
    EXPECT_DOUBLE_EQ(sweepFraction({{2, 0.8, 1.0}, {1, 0, 1}}), 1.0);
    EXPECT_DOUBLE_EQ(sweepFraction({}), 0.0);
}

TEST(SweepProgress, AFailedRunCountsOnlyWhatItDid) {
    // Resumed at 39 % and failed at 40 %: what it did, not the 61 % that was left of it, and
    // the other run's progress measures the rest. Without the flag it would count as done.
    SweepShare failed{6, 0.39, 0.40, true}, other{1, 0, 0.5, false};
    EXPECT_NEAR(sweepFraction({failed, other}), (0.06 + 0.5) / (0.06 + 1.0), 1e-12);
    failed.failed = false, failed.now = 1; // the same run, finished
    EXPECT_NEAR(sweepFraction({failed, other}), (3.66 + 0.5) / (3.66 + 1.0), 1e-12);
    // A run that failed before it did anything weighs nothing.
    EXPECT_DOUBLE_EQ(sweepFraction({{6, 0.39, 0.39, true}, other}), 0.5);
}

TEST(Analyze, ReadsTheSnapshotsTimeAndTheNearestHistoryRow) {
    const auto pvd =
        writeLog("analyze_test.pvd",
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n<Collection>\n"
                 "<DataSet timestep=\"0\" part=\"0\" file=\"vtk/particles_00000.vtu\"/>\n"
                 "<DataSet timestep=\"0.02\" part=\"0\" file=\"vtk/particles_00001.vtu\"/>\n"
                 "</Collection>\n</VTKFile>\n");
    const auto vtk = pvd.parent_path() / "vtk";
    EXPECT_EQ(snapshotTime(pvd, vtk / "particles_00001.vtu"), 0.02);
    EXPECT_EQ(snapshotTime(pvd, vtk / ".." / "vtk" / "particles_00000.vtu"), 0.0);
    EXPECT_FALSE(snapshotTime(pvd, vtk / "particles_00002.vtu"));
    // The same name in another run's vtk/ is another snapshot, of another time.
    EXPECT_FALSE(snapshotTime(pvd, "/elsewhere/vtk/particles_00001.vtu"));
    const auto csv = writeLog("analyze_test.csv", "time,liquid_left,x\n0,1,5\n0.0100004,0.8,6\n"
                                                  "0.0199998,0.61,7\n0.03,0.4,8\n");
    EXPECT_EQ(historyValueAt(csv, "liquid_left", 0.02), 0.61); // the nearest row, not the last
    EXPECT_EQ(historyValueAt(csv, "x", 0.0), 5.0);
    EXPECT_EQ(historyValueAt(csv, "liquid_left", 1.0), 0.4);
    EXPECT_FALSE(historyValueAt(csv, "missing", 0.02));
    EXPECT_FALSE(historyValueAt("no_such_file.csv", "liquid_left", 0.02));
}

// The rows a run wrote on its history's times, as its loop counts them (the stall check's fit
// is rebuilt from them after a restart): a row that reaches the next history time counts,
// also one a short step took just past it (0.0030004), and that time moves past it; a row
// written between them (0.0025, for a snapshot) does not. Times to 10 digits, within 1e-9.
TEST(Analyze, ReadsTheRowsOnTheHistorysTimesAsTheRunCountsThem) {
    const auto csv = writeLog("history_column_test.csv",
                              "time,liquid_left,granule_radius_of_gyration\n0,1,9\n0.001,1,10\n"
                              "0.002,0.9,11\n0.0025,0.85,99\n0.0030004,0.8,12\n"
                              "0.003999999999,0.7,13\n0.005,0.6,14\n");
    const auto c = historyColumnIn(csv, "granule_radius_of_gyration", 0.001, 0.004, 1e-3);
    EXPECT_EQ(c.value, (std::vector<double>{11, 12, 13}));
    EXPECT_EQ(c.time, (std::vector<double>{0.002, 0.0030004, 0.003999999999}));
    EXPECT_EQ(historyColumnIn(csv, "granule_radius_of_gyration", 0.001, 0.004, 0).value,
              (std::vector<double>{11, 99, 12, 13}));
    EXPECT_TRUE(historyColumnIn(csv, "missing", 0.0, 1.0, 1e-3).value.empty());
    EXPECT_TRUE(historyColumnIn(csv, "liquid_left", 0.005, 1.0, 1e-3).value.empty());
    // The first such row at or after a time: the one just past the multiple, not the next.
    const auto row = historyRowIn(csv, {"liquid_left"}, 0.003, 1.0, 1e-3);
    ASSERT_TRUE(row);
    EXPECT_EQ(*row, (std::vector<double>{0.0030004, 0.8}));
    const auto between = historyRowIn(csv, {"liquid_left"}, 0.0021, 1.0, 1e-3);
    ASSERT_TRUE(between);
    EXPECT_EQ((*between)[0], 0.0030004); // 0.0025 is not on the history's times
    // The run's first row, at t = 0, is on them (a window's start before its first end).
    const auto first = historyRowIn(csv, {"liquid_left"}, 0.0, 1.0, 1e-3);
    ASSERT_TRUE(first);
    EXPECT_EQ(*first, (std::vector<double>{0.0, 1.0}));
    EXPECT_EQ(historyColumnIn(csv, "granule_radius_of_gyration", -1.0, 0.002, 1e-3).value,
              (std::vector<double>{9, 10, 11}));
}
