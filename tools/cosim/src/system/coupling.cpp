// The coupling schemes' names and the stepping order a run resolves once (System::plan): the
// Gauss-Seidel order given, or the feedthrough-first order read from the model descriptions.
#include <set>

#include <fmt/format.h>

#include "hsuco/import/error.hpp"
#include "hsuco/system/system.hpp"

namespace hsuco {

std::string_view toString(Coupling c) {
    switch (c) {
        case Coupling::Jacobi:
            return "jacobi";
        case Coupling::GaussSeidel:
            return "gauss-seidel";
        case Coupling::FeedthroughFirst:
            return "feedthrough-first";
    }
    return "?";
}

Coupling parseCoupling(std::string_view name) {
    for (const Coupling c : {Coupling::FeedthroughFirst, Coupling::Jacobi, Coupling::GaussSeidel}) {
        if (name == toString(c)) {
            return c;
        }
    }
    throw Error(
        fmt::format("coupling '{}': expected feedthrough-first, jacobi or gauss-seidel", name));
}

System::StepPlan System::plan(const AlgorithmOptions& options) const {
    StepPlan p{options.step(), {}};
    if (options.coupling == Coupling::GaussSeidel) {
        const std::size_t n = components_.size();
        if (options.order.empty()) {
            for (std::size_t c = 0; c < n; ++c) {
                p.order.push_back(c);
            }
        } else {
            for (const auto& name : options.order) {
                p.order.push_back(indexOf(name));
            }
            if (std::set<std::size_t>(p.order.begin(), p.order.end()).size() != n ||
                p.order.size() != n) {
                throw Error("Gauss-Seidel order must name every component exactly once");
            }
        }
    } else if (options.coupling == Coupling::FeedthroughFirst) {
        p.order = feedthroughOrder();
    }
    return p;
}

// The components with a connected output of direct feedthrough first, then the others; each
// group in .ssd order.
std::vector<std::size_t> System::feedthroughOrder() const {
    std::vector<bool> first(components_.size(), false);
    for (const Link& link : links_) {
        if (link.feedthrough) {
            first[link.source] = true;
        }
    }
    std::vector<std::size_t> order;
    for (const bool group : {true, false}) {
        for (std::size_t c = 0; c < components_.size(); ++c) {
            if (first[c] == group) {
                order.push_back(c);
            }
        }
    }
    return order;
}

}  // namespace hsuco
