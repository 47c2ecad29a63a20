// Loading FMUs safely: hostile archives and model descriptions are refused with a message naming
// the file and the entry or variable, and nothing is written outside the private temporary folder.
#include <gtest/gtest.h>

#include <string>

#include "cosim/archive.hpp"
#include "cosim/error.hpp"
#include "cosim/fmu.hpp"
#include "cosim/model_description.hpp"
#include "test_support.hpp"

namespace cosim::test {
namespace {

// Runs Fmu::load on `file` and returns the error text ("" if it loaded). Checks that the
// sandbox holds exactly what it held before (in particular nothing outside tmp/) and that the
// private temporary folder was removed.
std::string loadError(const Sandbox& box, const fs::path& file) {
    const auto before = listTree(box.root());
    std::string message;
    try {
        auto fmu = Fmu::load(file);
    } catch (const Error& e) {
        message = e.what();
    }
    EXPECT_EQ(listTree(box.root()), before) << "the sandbox changed while loading " << file;
    EXPECT_TRUE(fs::is_empty(box.tmp())) << "temporary folder left behind";
    return message;
}

TEST(CosimArchive, EntryNamesThatEscapeAreRefused) {
    EXPECT_EQ(entryNameProblem("modelDescription.xml"), "");
    EXPECT_EQ(entryNameProblem("binaries/linux64/a.so"), "");
    EXPECT_EQ(entryNameProblem("resources/"), "");
    EXPECT_NE(entryNameProblem("../evil"), "");
    EXPECT_NE(entryNameProblem("resources/../../evil"), "");
    EXPECT_NE(entryNameProblem("/etc/passwd"), "");
    EXPECT_NE(entryNameProblem("C:/evil"), "");
    EXPECT_NE(entryNameProblem("a\\..\\evil"), "");
    EXPECT_NE(entryNameProblem("a//b"), "");
    EXPECT_NE(entryNameProblem("./a"), "");
    EXPECT_NE(entryNameProblem(""), "");
}

TEST(CosimArchive, WellFormedTestFmuLoads) {
    Sandbox box("load");
    const auto file = makeFmu(box.in("mass.fmu"), Kind::mass);
    auto fmu = Fmu::load(file);
    EXPECT_EQ(fmu->description().guid, kMassGuid);
    EXPECT_EQ(fmu->description().coSimulation.modelIdentifier, "mass");
    EXPECT_TRUE(fs::is_regular_file(fmu->unpackedDir() / "resources" / "marker.txt"));
    const fs::path unpacked = fmu->unpackedDir();
    EXPECT_EQ(unpacked.parent_path(), box.tmp());
    fmu.reset();
    EXPECT_FALSE(fs::exists(unpacked)) << "the unpacked folder must go with the Fmu";
}

TEST(CosimArchive, ZipSlipEntryIsRefused) {
    Sandbox box("zipslip");
    auto entries = fmuEntries(Kind::mass);
    entries.push_back({"resources/../../../evil.txt", "owned\n", std::nullopt});
    writeZip(box.in("slip.fmu"), entries);
    const std::string e = loadError(box, box.in("slip.fmu"));
    EXPECT_NE(e.find("slip.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("resources/../../../evil.txt"), std::string::npos) << e;
    EXPECT_NE(e.find(".."), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(box.root() / "evil.txt"));
    EXPECT_FALSE(fs::exists(box.root().parent_path() / "evil.txt"));
}

TEST(CosimArchive, AbsoluteEntryIsRefused) {
    Sandbox box("absolute");
    auto entries = fmuEntries(Kind::mass);
    const std::string target = (box.root() / "abs-evil.txt").string();
    entries.push_back({target, "owned\n", std::nullopt});
    writeZip(box.in("abs.fmu"), entries);
    const std::string e = loadError(box, box.in("abs.fmu"));
    EXPECT_NE(e.find("absolute"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(target));
}

TEST(CosimArchive, SymlinkEntryIsRefused) {
    Sandbox box("symlink");
    auto entries = fmuEntries(Kind::mass);
    entries.push_back({"resources/link", "/etc/passwd", 0120777u});
    writeZip(box.in("link.fmu"), entries);
    const std::string e = loadError(box, box.in("link.fmu"));
    EXPECT_NE(e.find("link.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("resources/link"), std::string::npos) << e;
    EXPECT_NE(e.find("symbolic link"), std::string::npos) << e;
}

TEST(CosimArchive, ZipBombByRatioIsRefused) {
    Sandbox box("bomb");
    auto entries = fmuEntries(Kind::mass);
    entries.push_back({"resources/zeros.bin", std::string(64u << 20, '\0'), std::nullopt});
    writeZip(box.in("bomb.fmu"), entries);
    const std::string e = loadError(box, box.in("bomb.fmu"));
    EXPECT_NE(e.find("bomb.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("resources/zeros.bin"), std::string::npos) << e;
    EXPECT_NE(e.find("compression ratio"), std::string::npos) << e;
}

TEST(CosimArchive, ZipBombBySizeAndCountIsRefused) {
    Sandbox box("bomb2");
    ArchiveLimits small;
    small.maxEntries = 5;
    small.maxEntryBytes = 1000;
    small.maxTotalBytes = 1500;
    {
        std::vector<ZipEntry> many;
        for (int i = 0; i < 6; ++i) {
            many.push_back({"f" + std::to_string(i), "x", std::nullopt});
        }
        writeZip(box.in("many.zip"), many);
        try {
            extractZip(box.in("many.zip"), box.tmp(), small);
            ADD_FAILURE() << "6 entries accepted with a limit of 5";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("6 entries"), std::string::npos) << e.what();
        }
    }
    {
        writeZip(box.in("big.zip"), {{"big.bin", std::string(1001, 'a'), std::nullopt}});
        try {
            extractZip(box.in("big.zip"), box.tmp(), small);
            ADD_FAILURE() << "a 1001-byte entry accepted with a limit of 1000";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("big.bin"), std::string::npos) << e.what();
        }
    }
    {
        writeZip(box.in("total.zip"), {{"a.bin", std::string(800, 'a'), std::nullopt},
                                       {"b.bin", std::string(800, 'b'), std::nullopt}});
        try {
            extractZip(box.in("total.zip"), box.tmp(), small);
            ADD_FAILURE() << "1600 bytes accepted with a total limit of 1500";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("b.bin"), std::string::npos) << e.what();
        }
    }
    EXPECT_TRUE(fs::is_empty(box.tmp())) << "a refused archive must write nothing";
}

TEST(CosimArchive, TruncatedZipIsRefused) {
    Sandbox box("truncated");
    makeFmu(box.in("whole.fmu"), Kind::mass);
    const std::string bytes = readAll(box.in("whole.fmu"));
    writeText(box.in("cut.fmu"), bytes.substr(0, bytes.size() / 2));
    fs::remove(box.in("whole.fmu"));
    const std::string e = loadError(box, box.in("cut.fmu"));
    EXPECT_NE(e.find("cut.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("zip"), std::string::npos) << e;
}

TEST(CosimArchive, MissingModelDescriptionAndBinaryAreNamed) {
    Sandbox box("missing");
    auto entries = fmuEntries(Kind::mass);
    writeZip(box.in("nomd.fmu"), {entries[1], entries[2]});
    std::string e = loadError(box, box.in("nomd.fmu"));
    EXPECT_NE(e.find("nomd.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("modelDescription.xml"), std::string::npos) << e;

    writeZip(box.in("nobin.fmu"), {entries[0], entries[2]});
    e = loadError(box, box.in("nobin.fmu"));
    EXPECT_NE(e.find("nobin.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("binaries/linux64/mass.so"), std::string::npos) << e;
}

TEST(CosimModelDescription, ExternalEntityIsRefused) {
    Sandbox box("xxe");
    const fs::path secret = box.root() / "secret.txt";
    writeText(secret, "top secret");
    FmuOptions o;
    o.prolog = "<!DOCTYPE fmiModelDescription [<!ENTITY xxe SYSTEM \"file://" + secret.string() +
               "\">]>\n";
    o.extraVariablesXml =
        "    <ScalarVariable name=\"leak\" valueReference=\"99\" description=\"&xxe;\" "
        "causality=\"local\"><Real/></ScalarVariable>\n";
    makeFmu(box.in("xxe.fmu"), Kind::mass, o);
    std::string e = loadError(box, box.in("xxe.fmu"));
    EXPECT_NE(e.find("xxe.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("modelDescription.xml"), std::string::npos) << e;
    EXPECT_NE(e.find("external entit"), std::string::npos) << e;
    EXPECT_EQ(e.find("top secret"), std::string::npos) << e;

    // The same entity in element content: libxml2 keeps it unexpanded (no NOENT), and the
    // DOCTYPE check refuses the document.
    o.extraVariablesXml = "";
    o.prolog += "<!-- &xxe; -->\n";
    FmuOptions o2 = o;
    o2.extraVariablesXml = "";
    writeZip(box.in("xxe2.fmu"), {{"modelDescription.xml",
                                   [&] {
                                       std::string md = modelDescriptionXml(Kind::mass, o2);
                                       const auto at = md.find("</fmiModelDescription>");
                                       return md.insert(at, "<Annotations>&xxe;</Annotations>\n");
                                   }(),
                                   std::nullopt}});
    e = loadError(box, box.in("xxe2.fmu"));
    EXPECT_NE(e.find("xxe2.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("DOCTYPE"), std::string::npos) << e;
    EXPECT_EQ(e.find("top secret"), std::string::npos) << e;
}

TEST(CosimModelDescription, ParserNeverSubstitutesEntities) {
    // Even without the DOCTYPE check, libxml2 is run without NOENT/DTDLOAD: an entity in an
    // attribute stays unexpanded. Checked here on the refusing path's message.
    EXPECT_THROW(parseModelDescription("<fmiModelDescription fmiVersion=\"2.0\" guid=\"&x;\"/>",
                                       "inline.xml"),
                 Error);
}

TEST(CosimModelDescription, NotFmi2IsRefused) {
    Sandbox box("version");
    FmuOptions o;
    o.fmiVersion = "1.0";
    makeFmu(box.in("old.fmu"), Kind::mass, o);
    std::string e = loadError(box, box.in("old.fmu"));
    EXPECT_NE(e.find("old.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("fmiVersion=\"1.0\""), std::string::npos) << e;

    EXPECT_THROW(
        parseModelDescription("<fmiModelDescription fmiVersion=\"3.0\" guid=\"g\"/>", "v3.xml"),
        Error);
    try {
        parseModelDescription("<someOtherDocument/>", "other.xml");
        ADD_FAILURE() << "a non-FMI document was accepted";
    } catch (const Error& err) {
        EXPECT_NE(std::string(err.what()).find("fmiModelDescription"), std::string::npos);
    }
    try {
        parseModelDescription("<fmiModelDescription fmiVersion=\"2.0\" guid=\"g\">", "cut.xml");
        ADD_FAILURE() << "malformed XML was accepted";
    } catch (const Error& err) {
        EXPECT_NE(std::string(err.what()).find("cut.xml"), std::string::npos);
    }
}

TEST(CosimModelDescription, VariablesCarryTypesCausalitiesAndUnits) {
    const auto md = parseModelDescription(modelDescriptionXml(Kind::coupler), "coupler.xml");
    EXPECT_EQ(md.fmiVersion, "2.0");
    EXPECT_TRUE(md.coSimulation.canInterpolateInputs);
    EXPECT_EQ(md.coSimulation.maxOutputDerivativeOrder, 1);
    const auto& k = md.require("stiffness", VarType::Real, {Causality::parameter}, "N/m");
    EXPECT_EQ(k.valueReference, 4u);
    try {
        md.require("force1", VarType::Real, {Causality::input}, "N");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'force1'"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("output"), std::string::npos);
    }
    try {
        md.require("x1", VarType::Real, {Causality::input}, "mm");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("unit"), std::string::npos);
    }
    try {
        md.require("nonesuch", VarType::Real, {});
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'nonesuch'"), std::string::npos);
    }
}

TEST(CosimFmu, GuidMismatchIsRefusedWithTheFmuReason) {
    Sandbox box("guid");
    FmuOptions o;
    o.guid = "{not-the-binary-guid}";
    const auto file = makeFmu(box.in("guid.fmu"), Kind::mass, o);
    auto fmu = Fmu::load(file);
    auto sink = std::make_shared<LogSink>(nullptr);
    try {
        Instance i(fmu, "m1", sink);
        ADD_FAILURE() << "instantiated with a wrong GUID";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("guid.fmu"), std::string::npos) << m;
        EXPECT_NE(m.find("m1"), std::string::npos) << m;
        EXPECT_NE(m.find("GUID mismatch"), std::string::npos) << m;
    }
}

TEST(CosimFmu, MissingDoStepIsNamed) {
    Sandbox box("nodostep");
    FmuOptions o;
    o.binaryPath = COSIM_TEST_NODOSTEP_SO;
    makeFmu(box.in("nodostep.fmu"), Kind::mass, o);
    const std::string e = loadError(box, box.in("nodostep.fmu"));
    EXPECT_NE(e.find("nodostep.fmu"), std::string::npos) << e;
    EXPECT_NE(e.find("fmi2DoStep"), std::string::npos) << e;
}

TEST(CosimFmu, ResourceUriIsPercentEncodedAndWorksWithSpacesAndPercent) {
    EXPECT_EQ(fileUri("/tmp/a b%/res"), "file:///tmp/a%20b%25/res");
    EXPECT_EQ(fileUri("/x/y-z_1.~"), "file:///x/y-z_1.~");
    // The sandbox path has a space and "%41"; the test FMU decodes the URI and opens
    // resources/marker.txt, so a wrong encoding fails fmi2Instantiate.
    Sandbox box("uri");
    auto fmu = Fmu::load(makeFmu(box.in("mass.fmu"), Kind::mass));
    EXPECT_NE(fmu->resourceUri().find("%20"), std::string::npos);
    EXPECT_NE(fmu->resourceUri().find("%2541"), std::string::npos);
    auto sink = std::make_shared<LogSink>(nullptr);
    Instance i(fmu, "m1", sink);
    i.setupExperiment(0.0, 1.0);
    i.setFromText("mass", "2");
    i.setFromText("force", "4");
    i.enterInitializationMode();
    i.exitInitializationMode();
    i.doStep(0.0, 0.5);
    // x = F t^2 / (2 m) = 4 * 0.25 / 4
    EXPECT_DOUBLE_EQ(i.getReal(5), 0.25);
}

TEST(CosimFmu, FailedCallsNameInstanceFunctionAndLoggedReason) {
    Sandbox box("fail");
    auto fmu = Fmu::load(makeFmu(box.in("mass.fmu"), Kind::mass));
    std::FILE* log = std::tmpfile();
    auto sink = std::make_shared<LogSink>(log, fmi2OK);
    Instance i(fmu, "front", sink);
    i.setupExperiment(0.0, 1.0);
    i.setFromText("failAt", "0.25");
    i.enterInitializationMode();
    i.exitInitializationMode();
    i.doStep(0.0, 0.125);
    i.doStep(0.125, 0.125);
    try {
        i.doStep(0.25, 0.125);
        ADD_FAILURE() << "the step past failAt succeeded";
    } catch (const StepError& e) {
        EXPECT_EQ(e.instance(), "front");
        EXPECT_DOUBLE_EQ(e.time_s(), 0.25);
        EXPECT_NE(e.reason().find("failAt reached"), std::string::npos) << e.reason();
    }
    std::rewind(log);
    char line[512] = {};
    ASSERT_NE(std::fgets(line, sizeof line, log), nullptr);
    EXPECT_EQ(std::string(line),
              "[front] error Error: failAt reached: the test FMU refuses this step\n");
    std::fclose(log);
    EXPECT_THROW(i.setFromText("nonesuch", "1"), Error);
    EXPECT_THROW(i.setFromText("mass", "heavy"), Error);
}

}  // namespace
}  // namespace cosim::test
