#include "logging.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <filesystem>

namespace p2f::app {

void setup_logging(const Verbosity& v) {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  sink->set_pattern("[%^%l%$] %v");
  auto logger = std::make_shared<spdlog::logger>("pore2field", sink);
  spdlog::level::level_enum level = spdlog::level::info;
  if (v.quiet) level = spdlog::level::warn;
  if (v.verbose == 1) level = spdlog::level::debug;
  if (v.verbose >= 2) level = spdlog::level::trace;
  sink->set_level(level);
  logger->set_level(spdlog::level::trace);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

void add_log_file(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, /*truncate=*/true);
  file->set_pattern("%Y-%m-%dT%H:%M:%S.%e [%l] %v");
  file->set_level(spdlog::level::debug);
  spdlog::default_logger()->sinks().push_back(file);
}

}  // namespace p2f::app
