#include "core/library_log.h"

#include <glog/logging.h>

#include <map>
#include <mutex>
#include <optional>
#include <tuple>

namespace pr {
namespace {

class CountingSink final : public google::LogSink {
 public:
  void send(google::LogSeverity severity, const char* /*full_filename*/, const char* base_filename, int line,
            const google::LogMessageTime& /*time*/, const char* message, size_t message_len) override {
    if (severity < google::GLOG_WARNING) return;
    LibraryLogEntry entry;
    entry.severity = severity == google::GLOG_WARNING ? "WARNING"
                     : severity == google::GLOG_ERROR ? "ERROR"
                                                      : "FATAL";
    entry.where = std::string(base_filename ? base_filename : "?") + ":" + std::to_string(line);
    entry.message.assign(message, message_len);
    std::lock_guard lock(mutex_);
    const auto key = std::make_tuple(entry.severity, entry.where, entry.message);
    auto found = index_.find(key);
    if (found == index_.end()) {
      if (entries_.size() + 1 >= kMaxLibraryLogEntries) {
        if (!other_) {
          entries_.push_back({"WARNING", "(other)", "further distinct messages", 0});
          other_ = entries_.size() - 1;
        }
        ++entries_[*other_].count;
        return;
      }
      found = index_.emplace(key, entries_.size()).first;
      entries_.push_back(std::move(entry));
    }
    ++entries_[found->second].count;
  }

  std::vector<LibraryLogEntry> snapshot() {
    std::lock_guard lock(mutex_);
    return entries_;
  }

 private:
  std::mutex mutex_;
  std::vector<LibraryLogEntry> entries_;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index_;
  std::optional<std::size_t> other_;
};

CountingSink& sink() {
  static CountingSink* instance = new CountingSink;  // never destroyed: glog may log during exit
  return *instance;
}

}  // namespace

void init_library_logging() {
  static std::once_flag once;
  std::call_once(once, [] {
    FLAGS_logtostderr = false;
    FLAGS_alsologtostderr = false;
    FLAGS_stderrthreshold = google::GLOG_FATAL;
    FLAGS_minloglevel = google::GLOG_WARNING;
    if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging("paper_repro");
    // An empty destination turns glog's log files off for that severity.
    for (const google::LogSeverity severity :
         {google::GLOG_INFO, google::GLOG_WARNING, google::GLOG_ERROR, google::GLOG_FATAL})
      google::SetLogDestination(severity, "");
    google::AddLogSink(&sink());
  });
}

std::vector<LibraryLogEntry> library_log() { return sink().snapshot(); }

}  // namespace pr
