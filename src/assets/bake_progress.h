// Progress of long asset work (bakes, noise), shown as it goes: a caller-supplied sink gets
// the stage and the fraction done, at most every few hundred milliseconds.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace brume::assets {

using ProgressSink = std::function<void(const std::string& stage, double fraction)>;

class Progress {
public:
    explicit Progress(ProgressSink sink,
                      std::chrono::milliseconds interval = std::chrono::milliseconds(250));
    // Starts a stage of `total` steps (reported at 0).
    void stage(std::string name, std::uint64_t total);
    // Marks `done` of the stage's steps done; reports when the interval has passed. A count
    // below one already reported (a worker thread's older view) is ignored, so the
    // fraction shown never goes back.
    void advance(std::uint64_t done);
    // Reports the stage complete.
    void finish();

private:
    void report(double fraction);
    ProgressSink sink_;
    std::chrono::milliseconds interval_;
    std::chrono::steady_clock::time_point last_{};
    std::string stage_;
    std::uint64_t total_ = 1;
    std::uint64_t reported_ = 0;  // the highest count reported in this stage
};

}  // namespace brume::assets
