#include "jobs.h"

#include <algorithm>
#include <cstdio>
#include <random>

namespace spatialcot::studio {

std::string JobStateName(JobState state) {
  switch (state) {
    case JobState::kRunning:
      return "running";
    case JobState::kWaiting:
      return "waiting";
    case JobState::kDone:
      return "done";
    case JobState::kCancelled:
      return "cancelled";
    case JobState::kFailed:
      return "failed";
  }
  return "failed";
}

Job::Job(std::string id, std::string kind, bool start_paused)
    : id_(std::move(id)), kind_(std::move(kind)), paused_(start_paused) {}

JobState Job::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

size_t Job::event_count() const {
  std::lock_guard lock(mutex_);
  return events_.size();
}

void Job::Emit(const std::string& name, const Json& data) {
  std::string text = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  events_.push_back({name, std::move(text)});
  changed_.notify_all();
}

void Job::Finish(JobState state, const std::string& name, const Json& data) {
  std::string text = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  events_.push_back({name, std::move(text)});
  state_ = state;
  over_ = true;
  finished_at_ = std::chrono::steady_clock::now();
  changed_.notify_all();
}

bool Job::ReadEvents(size_t next, std::vector<JobEvent>* out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return next < events_.size() || over_; });
  for (size_t i = next; i < events_.size(); ++i) out->push_back(events_[i]);
  return !(over_ && next >= events_.size());
}

void Job::Cancel() {
  std::lock_guard lock(mutex_);
  cancel_ = true;
  changed_.notify_all();
}

bool Job::cancelled() const {
  std::lock_guard lock(mutex_);
  return cancel_;
}

GateDecision Job::Wait(Json view) {
  std::unique_lock lock(mutex_);
  view["waiting"] = paused_ && !cancel_;
  events_.push_back({"view", view.dump(-1, ' ', false, Json::error_handler_t::replace)});
  if (!paused_ && !cancel_) {
    changed_.notify_all();
    return {};
  }
  state_ = JobState::kWaiting;
  changed_.notify_all();
  changed_.wait(lock, [&] { return cancel_ || !paused_ || permits_ > 0 || goto_.has_value(); });
  state_ = JobState::kRunning;
  if (cancel_) return {GateDecision::Kind::kCancel, Vector2::Zero()};
  if (goto_) {
    const Vector2 p = *goto_;
    goto_.reset();
    return {GateDecision::Kind::kGoTo, p};
  }
  if (permits_ > 0) --permits_;
  return {};
}

Reply Job::Control(const std::string& action, const std::optional<Vector2>& point) {
  std::lock_guard lock(mutex_);
  if (over_) {
    return Reply::Error(409, "failed_precondition", "job " + id_ + " is over (" +
                                                        JobStateName(state_) + ")");
  }
  if (action == "step") {
    ++permits_;
  } else if (action == "play") {
    paused_ = false;
  } else if (action == "pause") {
    paused_ = true;
    permits_ = 0;
  } else if (action == "goto") {
    if (!point) return Reply::Error(400, "invalid_argument", "goto needs \"point\": [x, y]");
    if (state_ != JobState::kWaiting) {
      return Reply::Error(409, "failed_precondition",
                          "job " + id_ + " is not waiting for a subgoal (pause it first)");
    }
    goto_ = *point;
  } else {
    return Reply::Error(400, "invalid_argument",
                        "unknown action '" + action + "' (step, play, pause, goto)");
  }
  changed_.notify_all();
  return Reply::Ok(Json{{"ok", true}});
}

std::chrono::steady_clock::time_point Job::finished_at() const {
  std::lock_guard lock(mutex_);
  return finished_at_;
}

JobRegistry::JobRegistry(int max_running, double keep_finished_s, int max_finished)
    : max_running_(max_running), keep_finished_s_(keep_finished_s), max_finished_(max_finished) {
  // Job ids are not guessable from each other (another page's job is not one increment away).
  salt_ = std::random_device{}();
  salt_ = (salt_ << 32) ^ std::random_device{}();
}

JobRegistry::~JobRegistry() { Shutdown(); }

void JobRegistry::Forget() {
  for (auto it = threads_.begin(); it != threads_.end();) {
    const JobState s = it->first->state();
    if (s == JobState::kRunning || s == JobState::kWaiting) {
      ++it;
      continue;
    }
    if (it->second.joinable()) it->second.join();
    it = threads_.erase(it);
  }
  const auto now = std::chrono::steady_clock::now();
  std::vector<std::pair<std::chrono::steady_clock::time_point, std::string>> finished;
  for (const auto& [id, job] : jobs_) {
    const JobState s = job->state();
    if (s == JobState::kDone || s == JobState::kCancelled || s == JobState::kFailed) {
      finished.emplace_back(job->finished_at(), id);
    }
  }
  std::sort(finished.begin(), finished.end());
  const size_t excess =
      finished.size() > static_cast<size_t>(max_finished_) ? finished.size() - max_finished_ : 0;
  for (size_t i = 0; i < finished.size(); ++i) {
    const double age = std::chrono::duration<double>(now - finished[i].first).count();
    if (i < excess || age > keep_finished_s_) jobs_.erase(finished[i].second);
  }
}

Reply JobRegistry::Start(const std::string& kind, bool start_paused,
                         std::function<void(Job&)> body, std::shared_ptr<Job>* job) {
  std::lock_guard lock(mutex_);
  Forget();
  int running = 0;
  for (const auto& [id, j] : jobs_) {
    const JobState s = j->state();
    running += s == JobState::kRunning || s == JobState::kWaiting;
  }
  if (running >= max_running_) {
    return Reply::Error(429, "resource_exhausted",
                        std::to_string(running) + " episodes are running (--max-jobs " +
                            std::to_string(max_running_) + "); cancel one or wait");
  }
  char id[32];
  std::snprintf(id, sizeof(id), "j%016llx",
                static_cast<unsigned long long>((next_id_++ * 0x9E3779B97F4A7C15ull) ^ salt_));
  auto created = std::make_shared<Job>(id, kind, start_paused);
  jobs_[id] = created;
  threads_.emplace_back(created, std::thread([created, body = std::move(body)] { body(*created); }));
  *job = created;
  return Reply::Ok(Json{{"job", created->id()}, {"events", "/api/jobs/" + created->id() + "/events"}});
}

std::shared_ptr<Job> JobRegistry::Find(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

void JobRegistry::Shutdown() {
  std::vector<std::pair<std::shared_ptr<Job>, std::thread>> threads;
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, job] : jobs_) job->Cancel();
    threads.swap(threads_);
  }
  for (auto& [job, thread] : threads) {
    job->Cancel();
    if (thread.joinable()) thread.join();
  }
}

}  // namespace spatialcot::studio
