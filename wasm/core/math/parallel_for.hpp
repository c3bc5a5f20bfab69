// Static partition of an index range over native threads. Each index must be computed
// independently of the others, so the result does not depend on the thread count.
// The wasm build is single-threaded (no -pthread; see DESIGN.md §3): it always runs inline.
#pragma once

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

namespace anechoic {

// body(begin, end, worker) for contiguous chunks of [0, count); worker is 0..threads-1.
template <typename Body>
void parallelFor(int count, int threads, const Body& body) {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
    threads = 1;
#endif
    threads = std::max(1, std::min(threads, count));
    if (threads == 1) {
        if (count > 0) body(0, count, 0);
        return;
    }
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
    for (int w = 0; w < threads; ++w) {
        const int begin = static_cast<int>(static_cast<long long>(count) * w / threads);
        const int end = static_cast<int>(static_cast<long long>(count) * (w + 1) / threads);
        pool.emplace_back([&, begin, end, w] {
            try {
                body(begin, end, w);
            } catch (...) {
                errors[static_cast<std::size_t>(w)] = std::current_exception();
            }
        });
    }
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace anechoic
