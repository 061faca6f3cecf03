#include "core/progress.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>

namespace p2f {

namespace {

std::string format_duration(double s) {
  if (s < 0) return "?";
  const auto total = static_cast<long long>(s + 0.5);
  if (total < 60) return fmt::format("{}s", total);
  if (total < 3600) return fmt::format("{}m{:02d}s", total / 60, total % 60);
  return fmt::format("{}h{:02d}m", total / 3600, total / 60 % 60);
}

}  // namespace

Progress::Progress(std::string label, std::int64_t total, std::string unit, ProgressStyle style,
                   double log_interval)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(std::max<std::int64_t>(total, 1)),
      style_(style),
      log_interval_(log_interval) {
  if (style_ == ProgressStyle::automatic)
    style_ = isatty(STDERR_FILENO) ? ProgressStyle::bar : ProgressStyle::log_lines;
}

Progress::~Progress() {
  if (!finished_ && style_ == ProgressStyle::bar) std::fputc('\n', stderr);
}

double Progress::rate() const {
  const double t = clock_.seconds();
  return t > 0 ? static_cast<double>(done_) / t : 0.0;
}

double Progress::eta_seconds() const {
  const double r = rate();
  if (r <= 0) return -1.0;
  return static_cast<double>(total_ - done_) / r;
}

std::string Progress::line() const {
  const double fraction = std::clamp(static_cast<double>(done_) / static_cast<double>(total_), 0.0, 1.0);
  if (style_ == ProgressStyle::bar) {
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    return fmt::format("{} [{}{}] {:5.1f}% {}/{} {:.3g} {}/s ETA {}", label_, std::string(filled, '#'),
                       std::string(width - filled, '.'), 100 * fraction, done_, total_, rate(), unit_,
                       format_duration(eta_seconds()));
  }
  return fmt::format("{}: {}/{} {} ({:.1f}%), {:.3g} {}/s, ETA {}", label_, done_, total_, unit_,
                     100 * fraction, rate(), unit_, format_duration(eta_seconds()));
}

void Progress::update(std::int64_t done) {
  done_ = std::clamp<std::int64_t>(done, 0, total_);
  if (style_ == ProgressStyle::none || finished_) return;
  const double t = clock_.seconds();
  if (style_ == ProgressStyle::bar) {
    if (t - last_draw_ < 0.1) return;
    last_draw_ = t;
    fmt::print(stderr, "\r{}\x1b[K", line());
    std::fflush(stderr);
  } else {
    if (last_draw_ >= 0 && t - last_draw_ < log_interval_) return;
    if (last_draw_ < 0) {  // first call: start the interval, do not log 0%
      last_draw_ = t;
      return;
    }
    last_draw_ = t;
    spdlog::info("{}", line());
  }
}

void Progress::finish() {
  if (finished_) return;
  done_ = total_;
  finished_ = true;
  if (style_ == ProgressStyle::bar) {
    fmt::print(stderr, "\r{}\x1b[K\n", line());
  } else if (style_ == ProgressStyle::log_lines) {
    spdlog::info("{}: done, {} {} in {}", label_, total_, unit_, format_duration(clock_.seconds()));
  }
}

}  // namespace p2f
