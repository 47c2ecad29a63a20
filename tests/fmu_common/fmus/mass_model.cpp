// m·dv/dt = F(t) − k·x − c·v, dx/dt = v. States x [m], v [m/s].
#include <cstring>

#include "fmu/error.hpp"
#include "fmu/model.hpp"
#include "test_fmus.hpp"

namespace {

using namespace test_fmus::mass;

class MassModel final : public fmu::Model {
  public:
    std::size_t stateCount() const override { return 2; }

    void configure(const fmu::Values& v) override {
        m_kg_ = v.real(massValue);
        k_N_per_m_ = v.real(stiffness);
        c_Ns_per_m_ = v.real(damping);
        failAfter_s_ = v.real(failAfterTime);
        jacobian_ = v.boolean(useJacobian);
        band_ = v.boolean(useBandSolver);
        if (!(m_kg_ > 0.0)) {
            throw fmu::Error("mass = " + fmu::formatReal(m_kg_) + " kg (must be > 0)");
        }
    }

    fmu::IntegratorOptions integratorOptions(const fmu::Values&) const override {
        fmu::IntegratorOptions o;
        o.relativeTolerance = 1e-10;
        o.absoluteTolerance = 1e-12;
        if (band_) {
            o.linearSolver = fmu::LinearSolverKind::Band;
            o.upperBandwidth = 1;
            o.lowerBandwidth = 1;
        }
        return o;
    }

    void initialState(const fmu::Values& v, double, std::span<double> x) override {
        x[0] = v.real(x0);
        x[1] = v.real(v0);
        steps_ = 0;
    }

    void derivatives(const fmu::Values& v, double t, std::span<const double> x,
                     std::span<double> dxdt) override {
        if (t > failAfter_s_)
            throw fmu::Discard("refusing to evaluate after failAfterTime");
        dxdt[0] = x[1];
        dxdt[1] = (v.real(force) - k_N_per_m_ * x[0] - c_Ns_per_m_ * x[1]) / m_kg_;
    }

    bool hasJacobian() const override { return jacobian_; }
    void jacobian(const fmu::Values&, double, std::span<const double>, std::span<const double>,
                  fmu::JacobianRef& J) override {
        J.set(0, 1, 1.0);
        J.set(1, 0, -k_N_per_m_ / m_kg_);
        J.set(1, 1, -c_Ns_per_m_ / m_kg_);
    }

    void outputs(fmu::Values& v, double, std::span<const double> x) override {
        v.setReal(position, x[0]);
        v.setReal(velocity, x[1]);
        v.setReal(acceleration, (v.real(force) - k_N_per_m_ * x[0] - c_Ns_per_m_ * x[1]) / m_kg_);
        v.setInteger(stepCount, steps_);
        v.setBoolean(moving, x[1] != 0.0);
    }

    double outputDerivative(const fmu::Values& v, double, std::span<const double> x,
                            fmu::ValueReference vr) override {
        if (vr == position)
            return x[1];
        return (v.real(force) - k_N_per_m_ * x[0] - c_Ns_per_m_ * x[1]) / m_kg_;  // velocity
    }

    void stepCompleted(fmu::Values&, double, std::span<double>) override { ++steps_; }

    std::vector<std::byte> saveExtra() const override {
        std::vector<std::byte> b(sizeof steps_);
        std::memcpy(b.data(), &steps_, sizeof steps_);
        return b;
    }
    void restoreExtra(std::span<const std::byte> b) override {
        if (b.size() != sizeof steps_)
            throw fmu::Error("mass: bad extra state");
        std::memcpy(&steps_, b.data(), sizeof steps_);
    }

  private:
    double m_kg_ = 1.0, k_N_per_m_ = 0.0, c_Ns_per_m_ = 0.0, failAfter_s_ = 1e300;
    bool jacobian_ = true, band_ = false;
    std::int32_t steps_ = 0;
};

}  // namespace

std::unique_ptr<fmu::Model> fmu::createModel(const ModelEnvironment&) {
    return std::make_unique<MassModel>();
}
