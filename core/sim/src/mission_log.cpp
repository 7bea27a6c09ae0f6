#include "surfscout/sim/mission_log.hpp"

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

namespace surfscout {

MissionLog::MissionLog()
    : file_sink_(std::make_shared<spdlog::sinks::ostream_sink_mt>(text_)),
      logger_(std::make_shared<spdlog::logger>(
          "surfscout",
          spdlog::sinks_init_list{file_sink_, std::make_shared<spdlog::sinks::stderr_sink_mt>()})) {
  logger_->set_pattern("[%H:%M:%S.%e] %v");
}

MissionLog::~MissionLog() = default;

void MissionLog::info(const std::string& text) { logger_->info(text); }

void MissionLog::warn(const std::string& text) { logger_->warn(text); }

void MissionLog::fileOnly(const std::string& text) {
  file_sink_->log(spdlog::details::log_msg("surfscout", spdlog::level::info, text));
}

std::string MissionLog::text() {
  logger_->flush();
  return text_.str();
}

}  // namespace surfscout
