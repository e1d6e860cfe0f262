#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace usar::journal {

/// Whole files replaced atomically (replace_atomically: temporary file, fsync,
/// rename, fsync of the folder) on a thread of their own, so that a caller on
/// a control loop never waits for the disk. An fsync costs tens of
/// milliseconds here when the disk is busy, and more under heavy I/O: on a
/// 10 Hz loop that is a missed command deadline for every robot of the process.
///
/// Newest content wins: a file submitted again before its write began is
/// written once, with the newest bytes; files are independent (one failing
/// does not hold the others). A failed write is retried at the file's next
/// submit (`failing()` tells a caller to submit again). `flush()` waits until everything submitted so far is on disk; the
/// destructor flushes, so a clean stop loses nothing.
///
/// What a crash can lose: the submits whose write had not finished (the window
/// is one fsync, usually tens of milliseconds); the file is then the previous
/// version, whole, never a torn one.
class BackgroundReplacer {
 public:
  /// Writes `bytes` as `path` (throws std::runtime_error on failure). The default is replace_atomically.
  using WriteFn = std::function<void(const std::string& path, const std::string& bytes)>;
  /// Called on the writer thread when a file's write fails after it last succeeded (once per
  /// failing stretch, not at every retry), and with an empty error when it succeeds again.
  using ReportFn = std::function<void(const std::string& path, const std::string& error)>;

  /// `what` names the files in errors ("the operator state file"). `on_settled` is called on the
  /// writer thread after every write (success or failure): a control loop waiting for a version
  /// to settle is woken by it.
  explicit BackgroundReplacer(std::string what, ReportFn report = {}, WriteFn write = {},
                              std::function<void()> on_settled = {});
  ~BackgroundReplacer();
  BackgroundReplacer(const BackgroundReplacer&) = delete;
  BackgroundReplacer& operator=(const BackgroundReplacer&) = delete;

  /// Hands `path`'s new content over, as the caller's `version` of it (increasing per file);
  /// returns at once.
  void submit(const std::string& path, std::string bytes, std::uint64_t version = 0);
  /// The version of `path`'s newest write that finished, successfully or not (0 if none): what
  /// a caller may acknowledge (after a failure, `failing()` says the disk does not have it).
  std::uint64_t settled_version(const std::string& path) const;
  /// Blocks until every submit made before the call has been written (or has failed).
  void flush();

  /// Whether `path`'s last write failed (its newest content is then not on disk).
  bool failing(const std::string& path) const;

  /// Writes that finished (successes and failures), for tests and logs.
  std::uint64_t writes_done() const;
  /// Submits that were superseded by a newer one for the same file before being written.
  std::uint64_t coalesced() const;

 private:
  void run();
  /// The oldest submit not yet written (pending or being written), 0 when none. Under mutex_.
  std::uint64_t oldest_unsettled() const;

  std::string what_;
  ReportFn report_;
  WriteFn write_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;     ///< the writer: work, or stop
  std::condition_variable progress_; ///< flush(): a write finished
  struct Pending {
    std::string bytes;        ///< the newest content
    std::uint64_t version = 0;  ///< its version
    std::uint64_t oldest = 0;   ///< number of the oldest submit it stands for (superseded ones included)
  };
  std::map<std::string, Pending> pending_;  ///< path -> what is not yet taken by the writer
  std::set<std::string> failing_;               ///< paths whose last write failed (reported)
  std::map<std::string, std::uint64_t> settled_;  ///< path -> version of its newest finished write
  std::function<void()> on_settled_;
  std::uint64_t submitted_ = 0;   ///< submits so far (each numbered 1, 2, ...)
  std::uint64_t in_flight_ = 0;   ///< `oldest` of the file being written, 0 when none
  std::uint64_t writes_done_ = 0;
  std::uint64_t coalesced_ = 0;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace usar::journal
