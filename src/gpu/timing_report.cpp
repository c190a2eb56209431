#include <algorithm>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "brume/gpu_timer.h"

namespace brume::gpu {

std::vector<PassStats> summarize(const std::vector<std::vector<PassTime>>& frames) {
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> samples;
    for (const auto& frame : frames) {
        for (const auto& pass : frame) {
            if (!samples.count(pass.name)) order.push_back(pass.name);
            samples[pass.name].push_back(pass.gpu_ms);
        }
    }
    std::vector<PassStats> out;
    for (const auto& name : order) {
        auto v = samples[name];
        std::sort(v.begin(), v.end());
        PassStats s;
        s.name = name;
        s.samples = static_cast<std::uint32_t>(v.size());
        for (double x : v) s.mean_ms += x;
        s.mean_ms /= static_cast<double>(v.size());
        s.median_ms =
            v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
        s.min_ms = v.front();
        out.push_back(s);
    }
    return out;
}

std::string format_timing_table(const std::vector<PassStats>& stats) {
    std::size_t width = 4;
    for (const auto& s : stats) width = std::max(width, s.name.size());
    std::string out = fmt::format("{:<{}}  {:>10}  {:>10}  {:>10}  {:>7}\n", "pass", width,
                                  "median ms", "mean ms", "min ms", "frames");
    double total = 0.0;
    for (const auto& s : stats) {
        out += fmt::format("{:<{}}  {:>10.3f}  {:>10.3f}  {:>10.3f}  {:>7}\n", s.name, width,
                           s.median_ms, s.mean_ms, s.min_ms, s.samples);
        total += s.median_ms;
    }
    out += fmt::format("{:<{}}  {:>10.3f}\n", "total", width, total);
    return out;
}

std::string format_timing_json(const std::vector<PassStats>& stats, const std::string& device) {
    nlohmann::json j;
    j["device"] = device;
    j["passes"] = nlohmann::json::array();
    for (const auto& s : stats)
        j["passes"].push_back({{"name", s.name},
                               {"median_ms", s.median_ms},
                               {"mean_ms", s.mean_ms},
                               {"min_ms", s.min_ms},
                               {"frames", s.samples}});
    return j.dump(2);
}

}  // namespace brume::gpu
