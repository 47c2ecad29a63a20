// Runs a piece of FMU work on its own thread and waits a generous, fixed time for it: a call that
// never returns is reported by name and ends the test process (the thread cannot be cancelled,
// and the instance it uses may not be touched again), instead of hanging the test run.
#pragma once

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <type_traits>

namespace reliability {

inline constexpr std::chrono::seconds kHangLimit{30};  // every case takes well under 1 s

template <class F>
auto runBounded(const std::string& what, F&& work) {
    using Result = std::invoke_result_t<F>;
    auto task = std::make_shared<std::packaged_task<Result()>>(std::forward<F>(work));
    auto done = task->get_future();
    std::thread([task] { (*task)(); }).detach();
    if (done.wait_for(kHangLimit) == std::future_status::timeout) {
        std::fprintf(stderr, "HANG: %s did not return within %lld s\n", what.c_str(),
                     static_cast<long long>(kHangLimit.count()));
        std::fflush(stderr);
        std::_Exit(3);
    }
    return done.get();
}

}  // namespace reliability
