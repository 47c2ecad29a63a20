// The master under hostile and careless use (issue 15): output files never written through a
// planted link or into a device/FIFO, a journal never silently replaced, resume refused when the
// system's or an FMU's bytes changed, non-finite metrics failing their point, `info` never
// running the FMU's code, unconnected inputs named, nonsense options refused by name, and the
// messages of the odd cases. Every hostile file is made by the test in its own sandbox.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace hsuco::test {
namespace {

class CosimHostile : public ::testing::Test {
  protected:
    void SetUp() override {
        box_ = twoMassSandbox("hostile");
        writeText(box_->in("grid.toml"), R"([study]
system = "two-mass.ssd"

[[parameter]]
variable = "coupler.stiffness"
values = [50, 100]

[metrics]
collect = ["body.x"]
)");
    }
    fs::path in(const std::string& f) const { return box_->in(f); }
    fs::path root(const std::string& f) const { return box_->root() / f; }
    // `hsu-cosim study grid.toml --out DIR ARGS...` in process; stderr into *err.
    int study(const fs::path& out, std::vector<std::string> args, std::string* err) const {
        args.insert(args.begin(), {"study", in("grid.toml").string(), "--threads", "1", "--no-plot",
                                   "--out", out.string()});
        return cli(args, nullptr, err);
    }
    std::unique_ptr<Sandbox> box_;
};

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// ---- 1. output files ----

TEST_F(CosimHostile, SymlinksPlantedAtTheTemporaryAndTheJournalAreNotFollowed) {
    const fs::path victim = root("victim.txt");
    writeText(victim, "precious\n");
    fs::create_directories(root("sim"));
    // The name the old writer used for its temporary, and the journal.
    fs::create_symlink(victim, root("sim/run.csv.part"));
    std::string err;
    ASSERT_EQ(cli({"simulate", in("two-mass.ssd").string(), "--out", root("sim/run.csv").string()},
                  nullptr, &err),
              0)
        << err;
    EXPECT_EQ(readAll(victim), "precious\n");
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(root("sim/run.csv"))));

    fs::create_directories(root("st"));
    fs::create_symlink(victim, root("st/journal.tsv"));
    EXPECT_EQ(study(root("st"), {"--overwrite"}, &err), 1);
    EXPECT_TRUE(contains(err,
                         "journal.tsv: exists and is a symbolic link; refusing to write "
                         "through or over it"))
        << err;
    EXPECT_EQ(readAll(victim), "precious\n");
    // The same for a planted sweep.csv: refused before any point runs, the target untouched.
    fs::remove(root("st/journal.tsv"));
    fs::create_symlink(victim, root("st/sweep.csv"));
    EXPECT_EQ(study(root("st"), {}, &err), 1);
    EXPECT_TRUE(contains(err, "sweep.csv: exists and is a symbolic link")) << err;
    EXPECT_FALSE(fs::exists(root("st/journal.tsv"))) << "a point ran";
    EXPECT_EQ(readAll(victim), "precious\n");
}

TEST_F(CosimHostile, OutToADeviceOrFifoIsRefusedBeforeAnyPointRuns) {
    std::string err;
    EXPECT_EQ(study("/dev/null", {}, &err), 1);
    EXPECT_TRUE(contains(err, "--out /dev/null: exists and is a device, not a folder")) << err;
    EXPECT_FALSE(contains(err, "point 1/")) << err;

    EXPECT_EQ(cli({"simulate", in("two-mass.ssd").string(), "--out", "/dev/null"}, nullptr, &err),
              1);
    EXPECT_TRUE(contains(err, "--out /dev/null: exists and is a device; refusing")) << err;
    struct stat st {};
    ASSERT_EQ(::stat("/dev/null", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null was replaced";

    const fs::path fifo = root("pipe.csv");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(cli({"simulate", in("two-mass.ssd").string(), "--out", fifo.string()}, nullptr, &err),
              1);
    EXPECT_TRUE(contains(err, "pipe.csv: exists and is a FIFO; refusing")) << err;
    EXPECT_FALSE(fs::exists(root("pipe.json"))) << "the run went ahead";
}

// ---- 2. resume fingerprint ----

TEST_F(CosimHostile, ResumeRefusesAnEditedBindingOrAnFmuWithOtherBytes) {
    std::string err;
    ASSERT_EQ(study(root("r"), {}, &err), 0) << err;
    // An edited parameter binding: same names, GUIDs and points.
    TwoMassSsdOptions edited;
    edited.couplerParameters = {{"damping", "0.5"}};
    writeText(in("two-mass.ssd"), twoMassSsdXml(edited));
    EXPECT_EQ(study(root("r"), {"--resume"}, &err), 1);
    EXPECT_TRUE(contains(err, "was written for another study or settings")) << err;
    EXPECT_TRUE(contains(err, "sha256 system: '")) << err;
    EXPECT_TRUE(contains(err, "two-mass.ssd)' then")) << err;
    // The system back, the mass FMU rebuilt with the same GUID and variables, other bytes.
    writeText(in("two-mass.ssd"), twoMassSsdXml());
    auto entries = fmuEntries(Kind::Mass);
    entries.push_back({"resources/other-physics.txt", "stiffer\n", 0100644u});
    writeZip(in("mass.fmu"), entries);
    EXPECT_EQ(study(root("r"), {"--resume"}, &err), 1);
    EXPECT_TRUE(contains(err, "sha256 fmu body: '")) << err;
    EXPECT_FALSE(contains(err, "sha256 system")) << err;
    EXPECT_FALSE(contains(err, "sha256 fmu coupler")) << err;
}

// ---- 3. a folder with a journal ----

TEST_F(CosimHostile, FolderWithAJournalNeedsResumeOrOverwrite) {
    std::string err;
    ASSERT_EQ(study(root("j"), {}, &err), 0) << err;
    const std::string journal = readAll(root("j/journal.tsv"));
    EXPECT_EQ(study(root("j"), {}, &err), 1);
    EXPECT_TRUE(contains(err, "holds " + root("j/journal.tsv").string() +
                                  " of an earlier run; pass --resume to run only its missing "
                                  "points, or --overwrite to start over"))
        << err;
    EXPECT_EQ(readAll(root("j/journal.tsv")), journal) << "the journal was touched";
    EXPECT_EQ(study(root("j"), {"--overwrite"}, &err), 0) << err;
    EXPECT_EQ(study(root("j"), {"--resume"}, &err), 0) << err;
    EXPECT_NE(study(root("j"), {"--resume", "--overwrite"}, &err), 0);
    EXPECT_TRUE(contains(err, "excludes")) << err;
}

// ---- 4. non-finite metrics ----

TEST_F(CosimHostile, NonFiniteMetricFailsItsPointNamingTheMetric) {
    FmuOptions nan;
    nan.binaryPath = COSIM_TEST_NAN_SO;
    makeFmu(in("mass.fmu"), Kind::Mass, nan);
    std::string err;
    EXPECT_EQ(study(root("n"), {}, &err), 2) << err;
    const std::string csv = readAll(root("n/sweep.csv"));
    EXPECT_TRUE(contains(csv,
                         "50,,failed: metric 'body.x' is nan (returned by the FMU with "
                         "fmi2OK)\n"))
        << csv;
    EXPECT_FALSE(contains(csv, ",ok\n")) << csv;
    EXPECT_TRUE(contains(err, "2 of 2 points failed; first: point 0")) << err;
}

// ---- 5. info reads the archive only ----

TEST_F(CosimHostile, InfoDoesNotRunTheFmusCode) {
    FmuOptions ctor;
    ctor.binaryPath = COSIM_TEST_CONSTRUCTOR_SO;
    makeFmu(in("ctor.fmu"), Kind::Mass, ctor);
    const fs::path marker = root("constructor-ran");
    setenv("HSU_TEST_MARKER", marker.c_str(), 1);
    std::string out, err;
    EXPECT_EQ(cli({"info", in("ctor.fmu").string()}, &out, &err), 0) << err;
    EXPECT_TRUE(contains(out, "GUID:             {6d1f4a0c-mass-0001}")) << out;
    EXPECT_FALSE(fs::exists(marker)) << "info ran the FMU's ELF constructor";
    // The control: loading the FMU to run it does run the constructor, so the marker works.
    EXPECT_EQ(cli({"simulate", in("ctor.fmu").string(), "--stop-time", "0.01", "--out",
                   root("ctor/run.csv").string()},
                  nullptr, &err),
              0)
        << err;
    EXPECT_TRUE(fs::exists(marker));
    unsetenv("HSU_TEST_MARKER");
}

// ---- 7. unconnected inputs ----

TEST_F(CosimHostile, UnconnectedInputIsAnErrorOrNamedInTheMetadata) {
    std::string ssd = twoMassSsdXml();
    const std::string force =
        "      <ssd:Connection startElement=\"coupler\" startConnector=\"force1\" "
        "endElement=\"body\" endConnector=\"force\"/>\n";
    ASSERT_TRUE(contains(ssd, force));
    ssd.erase(ssd.find(force), force.size());
    writeText(in("open.ssd"), ssd);
    std::string err;
    EXPECT_EQ(cli({"simulate", in("open.ssd").string(), "--out", root("o/run.csv").string()},
                  nullptr, &err),
              1);
    EXPECT_TRUE(contains(err,
                         "open.ssd: 1 input(s) connected to nothing: body.force (they would "
                         "keep their start values; connect them, or pass "
                         "--allow-unconnected)"))
        << err;
    EXPECT_EQ(cli({"simulate", in("open.ssd").string(), "--allow-unconnected", "--out",
                   root("o/run.csv").string()},
                  nullptr, &err),
              0)
        << err;
    EXPECT_TRUE(
        contains(readAll(root("o/run.json")), "\"unconnected_inputs\": [\n    \"body.force\"\n  ]"))
        << readAll(root("o/run.json"));
}

TEST(CosimHostileVehicle, RideSsdMissingOneWheelForceConnectionIsRefused) {
    const fs::path fmus = COSIM_TEST_FMU_DIR;
    if (!fs::exists(fmus / "hsu.fmu") || !fs::exists(fmus / "hull.fmu")) {
        GTEST_SKIP() << "hsu.fmu and hull.fmu not built in " << fmus;
    }
    Sandbox box("ride-open");
    std::string ssd = readAll(COSIM_TEST_RIDE_SSD);
    const std::string needle = "endConnector=\"wheelForce[3]\"";
    const auto at = ssd.find(needle);
    ASSERT_NE(at, std::string::npos);
    const auto from = ssd.rfind('<', at);
    const auto to = ssd.find('>', at);
    ssd.erase(from, to + 1 - from);
    writeText(box.in("ride.ssd"), ssd);
    std::string err;
    EXPECT_EQ(cli({"simulate", box.in("ride.ssd").string(), "--fmu-dir", fmus.string(), "--out",
                   (box.root() / "run.csv").string()},
                  nullptr, &err),
              1);
    EXPECT_TRUE(contains(err, "1 input(s) connected to nothing: hull.wheelForce[3]")) << err;
}

// ---- 8. nonsense options ----

TEST_F(CosimHostile, NonsenseOptionsAreRefusedNamingThem) {
    const std::string ssd = in("two-mass.ssd").string();
    const std::string out = root("x/run.csv").string();
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {{"simulate", ssd, "--step", "0.5", "--stop-time", "0.5", "--out", out},
         "--step 0.5 s is not shorter than --stop-time 0.5 s"},
        {{"simulate", ssd, "--order", "coupler,body", "--out", out},
         "--order is the Gauss-Seidel order: pass --coupling gauss-seidel with it"},
        {{"simulate", ssd, "--step-threads", "2", "--out", out},
         "--step-threads 2 runs the Jacobi fmi2DoStep calls in parallel: pass --coupling jacobi"},
        {{"simulate", ssd, "--coupling", "staggered", "--out", out},
         "--coupling: staggered not in {feedthrough-first,jacobi,gauss-seidel}"},
        {{"simulate", ssd, "--fmu-dir", root("missing").string(), "--out", out},
         "--fmu-dir: Directory does not exist"},
        {{"study", in("grid.toml").string(), "--threads", "-1"},
         "--threads: '-1' is not a thread count in [0, 256] (0: all cores)"},
        {{"study", in("grid.toml").string(), "--threads", "100000"},
         "'100000' is not a thread count in [0, 256]"},
        {{"study", in("grid.toml").string(), "--point-timeout", "nan"},
         "--point-timeout: 'nan' is not a finite number of seconds >= 0 (0: no limit)"},
        {{"study", in("grid.toml").string(), "--point-timeout", "inf"},
         "'inf' is not a finite number of seconds >= 0"},
        {{"study", in("grid.toml").string(), "--point-timeout", "-1"},
         "--point-timeout: '-1' is not a finite number of seconds >= 0 (0: no limit)"},
        {{"study", in("grid.toml").string(), "--set", "coupler.stiffness=7", "--out",
          root("s").string()},
         "--set coupler.stiffness=7: the study varies coupler.stiffness (column "
         "'coupler.stiffness'), so every point would overwrite it"},
    };
    for (const auto& c : cases) {
        std::string err;
        EXPECT_NE(cli(c.args, nullptr, &err), 0) << c.args[2];
        EXPECT_TRUE(contains(err, c.message)) << "expected: " << c.message << "\ngot: " << err;
        EXPECT_LT(err.size(), 400u) << err;  // one readable line, no 309-digit number
    }
    EXPECT_FALSE(fs::exists(root("x/run.json")));
    EXPECT_FALSE(fs::exists(root("s/journal.tsv")));
}

TEST_F(CosimHostile, InputAndOutputOnOneValueReferenceAreRefused) {
    FmuOptions o;
    o.extraVariablesXml =
        "    <ScalarVariable name=\"forceEcho\" valueReference=\"4\" causality=\"output\" "
        "variability=\"continuous\" initial=\"calculated\"><Real unit=\"N\"/></ScalarVariable>\n";
    makeFmu(in("alias.fmu"), Kind::Mass, o);
    std::string err;
    EXPECT_EQ(cli({"info", in("alias.fmu").string()}, nullptr, &err), 1);
    EXPECT_TRUE(contains(err,
                         "variables 'force' (input) and 'forceEcho' (output) share the Real "
                         "value reference 4: an input and an output must not be aliases"))
        << err;
}

TEST_F(CosimHostile, SspSourcesThatLeaveTheArchiveAreRefused) {
    for (const std::string& source : {in("mass.fmu").string(), std::string("../mass.fmu"),
                                      std::string("resources/../../mass.fmu")}) {
        TwoMassSsdOptions o;
        o.massSource = source;
        writeZip(in("bad.ssp"), {{"SystemStructure.ssd", twoMassSsdXml(o), std::nullopt},
                                 {"coupler.fmu", readAll(in("coupler.fmu")), std::nullopt}});
        std::string err;
        EXPECT_EQ(cli({"simulate", in("bad.ssp").string(), "--out", root("p/run.csv").string()},
                      nullptr, &err),
                  1)
            << source;
        const std::string why =
            source.front() == '/' ? "is an absolute path" : "leaves the archive";
        EXPECT_TRUE(contains(
            err, "bad.ssp: SystemStructure.ssd: component 'body': source '" + source + "' " + why))
            << err;
    }
}

// ---- 10. a single hull FMU ----

TEST(CosimHostileVehicle, HullFmuAloneRuns) {
    const fs::path fmus = COSIM_TEST_FMU_DIR;
    if (!fs::exists(fmus / "hull.fmu")) {
        GTEST_SKIP() << "hull.fmu not built in " << fmus;
    }
    Sandbox box("hull-alone");
    std::string out, err;
    EXPECT_EQ(cli({"simulate", (fmus / "hull.fmu").string(), "--stop-time", "0.05", "--out",
                   (box.root() / "hull.csv").string()},
                  &out, &err),
              0)
        << err;
    EXPECT_TRUE(contains(out, "simulated 0.05 s")) << out;
}

// ---- 11. messages ----

TEST_F(CosimHostile, MessagesNameTheActualProblem) {
    std::string err;
    EXPECT_EQ(cli({"simulat", in("two-mass.ssd").string()}, nullptr, &err), 64);
    EXPECT_TRUE(contains(err, "unknown command 'simulat'; commands: info, simulate, sweep, study"))
        << err;

    EXPECT_EQ(cli({"simulate", in("two-mass.ssd").string(), "--set", "coupler.stifness=3", "--out",
                   root("m/run.csv").string()},
                  nullptr, &err),
              1);
    EXPECT_TRUE(contains(err,
                         "component 'coupler' has no variable 'stifness'; nearest: "
                         "'coupler.stiffness'"))
        << err;
    EXPECT_EQ(cli({"simulate", in("two-mass.ssd").string(), "--set", "dampin=3", "--out",
                   root("m/run.csv").string()},
                  nullptr, &err),
              1);
    EXPECT_TRUE(contains(err, "no component has a variable 'dampin'; nearest: 'damping'")) << err;

    fs::create_directories(in("folder.fmu"));
    EXPECT_EQ(cli({"info", in("folder.fmu").string()}, nullptr, &err), 1);
    EXPECT_TRUE(contains(err, "folder.fmu: is a folder, not a file")) << err;
    ASSERT_EQ(::mkfifo(in("fifo.ssd").c_str(), 0600), 0);
    EXPECT_EQ(cli({"simulate", in("fifo.ssd").string()}, nullptr, &err), 1);
    EXPECT_TRUE(contains(err, "fifo.ssd: is a FIFO, not a file")) << err;

    FmuOptions huge;
    huge.prolog = "<!-- " + incompressible((16u << 20) + 100) + " -->\n";
    makeFmu(in("huge.fmu"), Kind::Mass, huge);
    EXPECT_EQ(cli({"info", in("huge.fmu").string()}, nullptr, &err), 1);
    EXPECT_TRUE(contains(err, in("huge.fmu").string() + ": entry 'modelDescription.xml' is 167"))
        << err.substr(0, 400);
    EXPECT_TRUE(contains(err, " bytes, more than the limit of 16777216")) << err.substr(0, 400);
    EXPECT_FALSE(contains(err, "hsu-cosim-")) << "named by the temporary folder: " << err;

    EXPECT_EQ(
        cli({"sweep", in("two-mass.ssd").string(), "--orifice-mm", "1:8:1e-20"}, nullptr, &err), 1);
    EXPECT_TRUE(contains(err,
                         "--orifice-mm: '1:8:1e-20': 7e+20 values, more than the limit of "
                         "100000 (STEP 1e-20 is too small for STOP - START = 7)"))
        << err;
}

TEST(CosimHostileVehicle, FailedInitialisationCallsNoTerminateInInitialisationMode) {
    const fs::path fmus = COSIM_TEST_FMU_DIR;
    if (!fs::exists(fmus / "hsu.fmu") || !fs::exists(fmus / "hull.fmu")) {
        GTEST_SKIP() << "hsu.fmu and hull.fmu not built in " << fmus;
    }
    Sandbox box("init-fails");
    std::string err;
    // A sprung mass of zero: the static equilibrium fails in initialisation mode.
    EXPECT_EQ(cli({"simulate", "--fmu-dir", fmus.string(), "--set", "hull.sprungMass=0",
                   "--stop-time", "0.05", "--out", (box.root() / "run.csv").string()},
                  nullptr, &err),
              1);
    // The hull's own log line and the error; before, six "[hsuN] ... fmi2Terminate: illegal
    // call sequence: not allowed in state initializationMode" lines came first.
    EXPECT_TRUE(contains(err, "VehicleParameters.sprungMass = 0 is invalid")) << err;
    EXPECT_FALSE(contains(err, "fmi2Terminate")) << err;
    EXPECT_FALSE(contains(err, "[hsu")) << err;
}

}  // namespace
}  // namespace hsuco::test
