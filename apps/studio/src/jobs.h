// Episodes running in the background (docs/studio.md, "Jobs"): each job has its own thread,
// world, reasoner and event log; event streams read the log from its start; a house job in step
// mode waits at a gate before every reasoning step for the page's control.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "reply.h"
#include "spatialcot/core/geometry.h"

namespace spatialcot::studio {

enum class JobState { kRunning, kWaiting, kDone, kCancelled, kFailed };
std::string JobStateName(JobState state);

struct JobEvent {
  std::string name;  // "start", "step", "view", "done", "cancelled", "failed"
  std::string data;  // JSON text
};

/// What a waiting reasoning step was told to do.
struct GateDecision {
  enum class Kind { kAnswer, kGoTo, kCancel };
  Kind kind = Kind::kAnswer;
  Vector2 point_norm = Vector2::Zero();
};

class Job {
 public:
  Job(std::string id, std::string kind, bool start_paused);

  const std::string& id() const { return id_; }
  const std::string& kind() const { return kind_; }
  JobState state() const;
  size_t event_count() const;

  /// Appends an event and wakes the streams.
  void Emit(const std::string& name, const Json& data);
  /// The last event: done / cancelled / failed, and the state it leaves.
  void Finish(JobState state, const std::string& name, const Json& data);
  /// Copies the events from `next` on into `out`, waiting up to `timeout` for one when there is
  /// none yet. False when the job is over and `next` is past its last event.
  bool ReadEvents(size_t next, std::vector<JobEvent>* out, std::chrono::milliseconds timeout);

  // --- cancel and the step gate ---
  void Cancel();
  bool cancelled() const;
  /// Called by the episode before a reasoning step: emits `view` (a "view" event; its "waiting"
  /// set to whether the job will wait) and, in step mode, waits (state kWaiting, set with the
  /// event, so a control that answers the event finds the job waiting) for Control; in play mode
  /// returns at once.
  GateDecision Wait(Json view);
  /// "step", "play", "pause" or "goto" with a point. 409 when the job is over, or for "goto"
  /// when it is not waiting.
  Reply Control(const std::string& action, const std::optional<Vector2>& point);

  std::chrono::steady_clock::time_point finished_at() const;

 private:
  const std::string id_;
  const std::string kind_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<JobEvent> events_;
  JobState state_ = JobState::kRunning;
  bool over_ = false;
  bool cancel_ = false;
  bool paused_ = false;
  int permits_ = 0;
  std::optional<Vector2> goto_;
  std::chrono::steady_clock::time_point finished_at_{};
};

/// The jobs of a studio: creation within the running limit, lookup, and forgetting finished
/// jobs after a while.
class JobRegistry {
 public:
  JobRegistry(int max_running, double keep_finished_s, int max_finished);
  ~JobRegistry();

  /// Starts `body` on its own thread as a new job; 429 when max_running jobs run.
  /// `body` must end the job with Job::Finish.
  Reply Start(const std::string& kind, bool start_paused, std::function<void(Job&)> body,
              std::shared_ptr<Job>* job);
  std::shared_ptr<Job> Find(const std::string& id);
  /// Cancels every job and joins their threads.
  void Shutdown();

 private:
  void Forget();
  std::mutex mutex_;
  const int max_running_;
  const double keep_finished_s_;
  const int max_finished_;
  uint64_t next_id_ = 1;
  uint64_t salt_ = 0;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  /// Each job's thread, joined once the job is over (at the next Start) or at Shutdown.
  std::vector<std::pair<std::shared_ptr<Job>, std::thread>> threads_;
};

}  // namespace spatialcot::studio
