// The two built FMUs as the reliability tests see them: the unpacked folder, the binary loaded
// once (dlopen), and the variable list read from the FMU's own modelDescription.xml with libxml2
// (so every parameter the XML declares is covered, including ones added later).
#pragma once

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fmu_harness.hpp"

namespace reliability {

struct Variable {
    std::string name;
    fmi2ValueReference vr = 0;
    std::string causality;    // parameter, input, output, local, ...
    std::string variability;  // fixed, tunable, continuous, ...
    std::string type;         // Real, Integer, Boolean, String
    std::string start;        // as written in the XML, empty if none
};

inline std::string attribute(xmlNode* node, const char* name) {
    xmlChar* v = xmlGetProp(node, reinterpret_cast<const xmlChar*>(name));
    if (!v)
        return {};
    std::string s(reinterpret_cast<const char*>(v));
    xmlFree(v);
    return s;
}

inline std::vector<Variable> readVariables(const std::string& fmuDir) {
    const std::string path = fmuDir + "/modelDescription.xml";
    std::unique_ptr<xmlDoc, decltype(&xmlFreeDoc)> doc(
        xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR), &xmlFreeDoc);
    if (!doc)
        throw std::runtime_error("cannot parse " + path);
    std::vector<Variable> out;
    for (xmlNode* mv = xmlDocGetRootElement(doc.get())->children; mv; mv = mv->next) {
        if (mv->type != XML_ELEMENT_NODE ||
            xmlStrcmp(mv->name, reinterpret_cast<const xmlChar*>("ModelVariables")) != 0)
            continue;
        for (xmlNode* sv = mv->children; sv; sv = sv->next) {
            if (sv->type != XML_ELEMENT_NODE)
                continue;
            Variable v;
            v.name = attribute(sv, "name");
            v.vr = static_cast<fmi2ValueReference>(std::stoul(attribute(sv, "valueReference")));
            v.causality = attribute(sv, "causality");
            v.variability = attribute(sv, "variability");
            for (xmlNode* t = sv->children; t; t = t->next) {
                if (t->type == XML_ELEMENT_NODE) {
                    v.type = reinterpret_cast<const char*>(t->name);
                    v.start = attribute(t, "start");
                }
            }
            out.push_back(std::move(v));
        }
    }
    if (out.empty())
        throw std::runtime_error("no variables in " + path);
    return out;
}

struct FmuUnderTest {
    std::string id;  // model identifier: hsu, hull
    harness::LoadedFmu loaded;
    std::vector<Variable> variables;

    FmuUnderTest(std::string identifier, const std::string& dir)
        : id(std::move(identifier)),
          loaded{dir, fmi2test::readGuid(dir),
                 std::make_unique<fmi2test::Library>(dir + "/binaries/linux64/" + id + ".so")},
          variables(readVariables(dir)) {}

    const Variable& variable(const std::string& name) const {
        for (const auto& v : variables) {
            if (v.name == name)
                return v;
        }
        throw std::runtime_error(id + ".fmu has no variable '" + name + "'");
    }
    fmi2ValueReference vr(const std::string& name) const { return variable(name).vr; }
    std::vector<Variable> select(const std::string& causality, const std::string& type) const {
        std::vector<Variable> s;
        for (const auto& v : variables) {
            if (v.causality == causality && v.type == type)
                s.push_back(v);
        }
        return s;
    }
    fmi2test::Library& lib() { return *loaded.lib; }
};

inline FmuUnderTest& hsu() {
    static FmuUnderTest f("hsu", HSU_FMU_DIR);
    return f;
}
inline FmuUnderTest& hull() {
    static FmuUnderTest f("hull", HULL_FMU_DIR);
    return f;
}

}  // namespace reliability
