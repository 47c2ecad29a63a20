// F = k·(x2 − x1 − L0) + d·(v2 − v1): no continuous state (no CVODE). needsResources is set to
// exercise the resource-location checks; resources/spring.txt is shipped.
#include "fmu/error.hpp"
#include "fmu/model.hpp"
#include "test_fmus.hpp"

namespace {

using namespace test_fmus::spring;

class SpringModel final : public fmu::Model {
  public:
    explicit SpringModel(std::filesystem::path resources) : resources_(std::move(resources)) {
        if (!std::filesystem::exists(resources_ / "spring.txt")) {
            throw fmu::Error("spring: resources/spring.txt not found in '" + resources_.string() +
                             "'");
        }
    }
    std::size_t stateCount() const override { return 0; }
    void initialState(const fmu::Values&, double, std::span<double>) override {}
    void derivatives(const fmu::Values&, double, std::span<const double>,
                     std::span<double>) override {}
    void outputs(fmu::Values& v, double, std::span<const double>) override {
        v.setReal(force, v.real(stiffness) * (v.real(x2) - v.real(x1) - v.real(length)) +
                             v.real(damping) * (v.real(v2) - v.real(v1)));
    }

  private:
    std::filesystem::path resources_;
};

}  // namespace

std::unique_ptr<fmu::Model> fmu::createModel(const ModelEnvironment& env) {
    return std::make_unique<SpringModel>(env.resourceDir);
}
