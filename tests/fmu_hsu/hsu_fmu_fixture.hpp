// The built hsu.fmu (unpacked folder), loaded once with dlopen, its variables read from its own
// modelDescription.xml (so the tests also check the XML), and an RAII instance.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmi2_loader.hpp"

namespace hsu_test {

struct HsuFmu {
    std::string dir = HSU_FMU_DIR;
    std::string guid = fmi2test::readGuid(HSU_FMU_DIR);
    fmi2test::Library lib{std::string(HSU_FMU_DIR) + "/binaries/linux64/hsu.so"};
    std::map<std::string, fmi2ValueReference> vr;

    HsuFmu() {
        std::ifstream in(dir + "/modelDescription.xml");
        std::stringstream s;
        s << in.rdbuf();
        const std::string xml = s.str();
        // <ScalarVariable name="N" valueReference="R" ...> as the generator writes it
        const std::string tag = "<ScalarVariable name=\"", ref = "\" valueReference=\"";
        for (auto at = xml.find(tag); at != std::string::npos; at = xml.find(tag, at + 1)) {
            const auto nameBegin = at + tag.size();
            const auto nameEnd = xml.find(ref, nameBegin);
            if (nameEnd == std::string::npos)
                break;
            vr[xml.substr(nameBegin, nameEnd - nameBegin)] =
                static_cast<fmi2ValueReference>(std::stoul(xml.substr(nameEnd + ref.size())));
        }
    }
    fmi2ValueReference ref(const std::string& name) const {
        const auto it = vr.find(name);
        if (it == vr.end())
            throw std::runtime_error("hsu.fmu has no variable '" + name + "'");
        return it->second;
    }
    std::string resourceUri() const { return "file://" + dir + "/resources"; }
};

inline HsuFmu& fmu() {
    static HsuFmu f;
    return f;
}

class Hsu {
  public:
    explicit Hsu(const std::string& name = "hsu", bool logging = true)
        : callbacks_(sink.functions()) {
        c = lib().Instantiate(name.c_str(), fmi2CoSimulation, fmu().guid.c_str(),
                              fmu().resourceUri().c_str(), &callbacks_, fmi2False,
                              logging ? fmi2True : fmi2False);
        if (!c)
            throw std::runtime_error("hsu instantiation failed: " + sink.all());
    }
    ~Hsu() {
        if (c)
            lib().FreeInstance(c);
    }
    Hsu(const Hsu&) = delete;
    Hsu& operator=(const Hsu&) = delete;

    static fmi2test::Library& lib() { return fmu().lib; }

    fmi2Status setReal(const std::string& name, double value) {
        const fmi2ValueReference r = fmu().ref(name);
        return lib().SetReal(c, &r, 1, &value);
    }
    fmi2Status setBoolean(const std::string& name, bool value) {
        const fmi2ValueReference r = fmu().ref(name);
        const fmi2Boolean b = value ? fmi2True : fmi2False;
        return lib().SetBoolean(c, &r, 1, &b);
    }
    fmi2Status setString(const std::string& name, const std::string& value) {
        const fmi2ValueReference r = fmu().ref(name);
        const fmi2String s = value.c_str();
        return lib().SetString(c, &r, 1, &s);
    }
    fmi2Status setDerivative(const std::string& name, double value) {
        const fmi2ValueReference r = fmu().ref(name);
        const fmi2Integer order = 1;
        return lib().SetRealInputDerivatives(c, &r, 1, &order, &value);
    }
    double real(const std::string& name) {
        const fmi2ValueReference r = fmu().ref(name);
        double v = -1e300;
        EXPECT_EQ(lib().GetReal(c, &r, 1, &v), fmi2OK) << name << "\n" << sink.all();
        return v;
    }
    bool boolean(const std::string& name) {
        const fmi2ValueReference r = fmu().ref(name);
        fmi2Boolean v = fmi2False;
        EXPECT_EQ(lib().GetBoolean(c, &r, 1, &v), fmi2OK) << name;
        return v != fmi2False;
    }
    fmi2Status enterInit() {
        const fmi2Status s = lib().SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
        if (s != fmi2OK)
            return s;
        return lib().EnterInitializationMode(c);
    }
    fmi2Status exitInit() { return lib().ExitInitializationMode(c); }
    fmi2Status step(double t, double h) { return lib().DoStep(c, t, h, fmi2True); }

    fmi2test::LogSink sink;
    fmi2Component c = nullptr;

  private:
    fmi2CallbackFunctions callbacks_;
};

// A CSV file of tests/data with a header line of column names.
struct Csv {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    const std::vector<double> column(const std::string& name) const {
        for (std::size_t j = 0; j < names.size(); ++j) {
            if (names[j] == name) {
                std::vector<double> c;
                for (const auto& r : rows)
                    c.push_back(r[j]);
                return c;
            }
        }
        throw std::runtime_error("no column " + name);
    }
};

inline Csv readCsv(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error("cannot read " + path);
    Csv csv;
    std::string line;
    std::getline(in, line);
    std::stringstream header(line);
    for (std::string n; std::getline(header, n, ',');)
        csv.names.push_back(n);
    while (std::getline(in, line)) {
        if (line.empty())
            continue;
        std::vector<double> row;
        std::stringstream s(line);
        for (std::string v; std::getline(s, v, ',');)
            row.push_back(std::stod(v));
        if (row.size() != csv.names.size())
            throw std::runtime_error("bad row in " + path + ": " + line);
        csv.rows.push_back(std::move(row));
    }
    return csv;
}

}  // namespace hsu_test
