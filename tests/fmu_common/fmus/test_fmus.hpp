// Value references of the two test FMUs built on fmu_common (shared by tables, models and tests).
//   mass:   m·a = F − k·x − c·v  (a point mass on an optional spring-damper to ground)
//   spring: F = k·(x2 − x1 − L0) + d·(v2 − v1)  (force on body 1; −F acts on body 2)
#pragma once

namespace test_fmus {

namespace mass {
enum Vr : unsigned {
    force = 1,           // input, N
    position = 2,        // output x, m
    velocity = 3,        // output v, m/s
    acceleration = 4,    // output a, m/s2 (output derivative by common's finite difference)
    massValue = 5,       // parameter fixed, kg
    stiffness = 6,       // parameter tunable, N/m
    damping = 7,         // parameter tunable, N.s/m
    x0 = 8,              // parameter fixed, m
    v0 = 9,              // parameter fixed, m/s
    failAfterTime = 10,  // parameter tunable, s: derivatives refuse (fmu::Discard) for t > this
    label = 11,          // parameter fixed String
    stepCount = 12,      // output discrete Integer: completed communication steps (extra data)
    moving = 13,         // output discrete Boolean: v != 0
    useJacobian = 14,    // parameter fixed Boolean: analytic Jacobian
    useBandSolver = 15,  // parameter fixed Boolean: band linear solver instead of dense
};
}  // namespace mass

namespace spring {
enum Vr : unsigned {
    x1 = 1,
    v1 = 2,
    x2 = 3,
    v2 = 4,         // inputs, m and m/s
    force = 5,      // output, N
    stiffness = 6,  // parameter tunable, N/m
    damping = 7,    // parameter tunable, N.s/m
    length = 8,     // parameter fixed, m
};
}  // namespace spring

}  // namespace test_fmus
