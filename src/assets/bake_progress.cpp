#include "assets/bake_progress.h"

#include <algorithm>

namespace brume::assets {

Progress::Progress(ProgressSink sink, std::chrono::milliseconds interval)
    : sink_(std::move(sink)), interval_(interval) {}

void Progress::stage(std::string name, std::uint64_t total) {
    stage_ = std::move(name);
    total_ = std::max<std::uint64_t>(total, 1);
    reported_ = 0;
    report(0.0);
}

void Progress::advance(std::uint64_t done) {
    if (done < reported_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < interval_) return;
    reported_ = done;
    report(std::min(1.0, double(done) / double(total_)));
}

void Progress::finish() {
    report(1.0);
}

void Progress::report(double fraction) {
    last_ = std::chrono::steady_clock::now();
    if (sink_) sink_(stage_, fraction);
}

}  // namespace brume::assets
