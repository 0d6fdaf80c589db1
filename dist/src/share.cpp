#include "draftlab/dist/share.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "draftlab/core/file.hpp"

namespace draftlab::dist {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Messages are "key=value" lines; a value loses its newlines (hosts and errors are one line).
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

std::string number_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::map<std::string, std::string> fields(const std::string& text, const char* kind) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kind) throw std::runtime_error(std::string("not a ") + kind + ": " + text);
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw std::runtime_error(std::string("malformed ") + kind + " line: " + line);
    out[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

double number_of(const std::map<std::string, std::string>& f, const std::string& key) {
  const auto it = f.find(key);
  if (it == f.end()) throw std::runtime_error("message without " + key);
  double v = 0;
  const auto r = std::from_chars(it->second.data(), it->second.data() + it->second.size(), v);
  if (r.ec != std::errc() || r.ptr != it->second.data() + it->second.size())
    throw std::runtime_error("message field " + key + " is not a number: " + it->second);
  return v;
}

std::string text_of(const std::map<std::string, std::string>& f, const std::string& key) {
  const auto it = f.find(key);
  return it == f.end() ? std::string() : it->second;
}

}  // namespace

std::string to_text(const RankReport& r) {
  std::ostringstream o;
  o << "report\nrank=" << r.rank << "\nhost=" << one_line(r.host) << "\njobs=";
  for (std::size_t i = 0; i < r.jobs_run.size(); ++i) o << (i ? "," : "") << r.jobs_run[i];
  o << "\nprepare_s=" << number_text(r.prepare_s) << "\nrun_s=" << number_text(r.run_s)
    << "\nwait_s=" << number_text(r.wait_s) << "\nwall_s=" << number_text(r.wall_s) << "\nnote=" << one_line(r.note)
    << "\nfailure=" << one_line(r.failure) << "\n";
  return o.str();
}

RankReport report_from_text(const std::string& text) {
  const auto f = fields(text, "report");
  RankReport r;
  r.rank = static_cast<int>(number_of(f, "rank"));
  r.host = text_of(f, "host");
  std::istringstream jobs(text_of(f, "jobs"));
  for (std::string j; std::getline(jobs, j, ',');) r.jobs_run.push_back(std::stoi(j));
  r.prepare_s = number_of(f, "prepare_s");
  r.run_s = number_of(f, "run_s");
  r.wait_s = number_of(f, "wait_s");
  r.wall_s = number_of(f, "wall_s");
  r.note = text_of(f, "note");
  r.failure = text_of(f, "failure");
  return r;
}

std::string to_text(const Event& e) {
  std::ostringstream o;
  o << "event\nrank=" << e.rank << "\nkind=" << static_cast<int>(e.kind) << "\njob=" << e.job
    << "\nseconds=" << number_text(e.seconds) << "\ntext=" << one_line(e.text) << "\n";
  return o.str();
}

Event event_from_text(const std::string& text) {
  const auto f = fields(text, "event");
  Event e;
  e.rank = static_cast<int>(number_of(f, "rank"));
  const int kind = static_cast<int>(number_of(f, "kind"));
  if (kind < 0 || kind > static_cast<int>(Event::Kind::failed)) throw std::runtime_error("unknown event kind");
  e.kind = static_cast<Event::Kind>(kind);
  e.job = static_cast<int>(number_of(f, "job"));
  e.seconds = number_of(f, "seconds");
  e.text = text_of(f, "text");
  return e;
}

ShareResult share(Team& team, Jobs& jobs, const std::function<void(const Event&)>& on_event, double report_wait_s,
                  bool every_rank_waits) {
  ShareResult result;
  RankReport& me = result.mine;
  me.rank = team.rank();
  me.host = team.host();
  if (team.size() == 1) return result;
  const auto start = Clock::now();
  const int rank = team.rank();
  const int size = team.size();
  const int n = jobs.count();
  if (team.root())
    for (int j = 0; j < n; ++j) result.stored_at_start += jobs.stored(j) ? 1 : 0;

  // Rank 0 hears events from its own loop and from the listener; one at a time.
  std::mutex heard;
  std::vector<RankReport> reports;
  // The ranks whose report (their last line of this share) has not come: only they are heard.
  std::vector<int> pending;
  for (int r = 1; r < size; ++r) pending.push_back(r);
  const auto still_pending = [&] {
    const std::lock_guard<std::mutex> hold(heard);
    return pending;
  };
  const auto hear = [&](const Message& m) {
    const std::lock_guard<std::mutex> hold(heard);
    if (m.text.rfind("report\n", 0) == 0) {
      reports.push_back(report_from_text(m.text));
      pending.erase(std::remove(pending.begin(), pending.end(), m.from_rank), pending.end());
    } else if (on_event) {
      on_event(event_from_text(m.text));
    }
  };
  const auto emit = [&](Event e) {
    e.rank = rank;
    if (!team.root()) return team.post(to_text(e));
    const std::lock_guard<std::mutex> hold(heard);
    if (on_event) on_event(e);
  };
  // Stopped and joined however share ends (a throwing wait must not leave a joinable thread).
  struct Listener {
    std::atomic<bool> stop{false};
    std::thread thread;
    bool joinable() const { return thread.joinable(); }
    void end() {
      stop = true;
      if (thread.joinable()) thread.join();
    }
    ~Listener() { end(); }
  } listener;
  if (team.root() && team.receive_from_thread())
    listener.thread = std::thread([&] {
      for (auto from = still_pending(); !listener.stop && !from.empty(); from = still_pending())
        if (auto m = team.receive(0.2, from)) hear(*m);
    });
  // Without a listener, rank 0 reads the others' news between its own jobs.
  const auto poll = [&] {
    if (team.root() && !listener.joinable())
      for (auto from = still_pending(); !from.empty(); from = still_pending()) {
        auto m = team.receive(0, from);
        if (!m) break;
        hear(*m);
      }
  };

  try {
    emit({.kind = Event::Kind::preparing});
    const auto t_prepare = Clock::now();
    jobs.prepare(rank, size);
    me.prepare_s = since(t_prepare);
    std::vector<int> order;
    for (int j = rank; j < n; j += size) order.push_back(j);
    for (int j = 0; j < n; ++j)
      if (j % size != rank) order.push_back(j);
    for (const int j : order) {
      poll();
      if (jobs.stored(j)) continue;
      const auto held = FileLock::try_take(jobs.lock_file(j));
      if (!held) continue;             // another rank is at it
      if (jobs.stored(j)) continue;    // finished by its holder between the two looks
      emit({.kind = Event::Kind::started, .job = j});
      const auto t_job = Clock::now();
      jobs.run(j);
      const double s = since(t_job);
      me.run_s += s;
      me.jobs_run.push_back(j);
      emit({.kind = Event::Kind::finished, .job = j, .seconds = s});
    }
  } catch (const std::exception& e) {
    // The job stays unstored: rank 0's ordinary pass meets it again and fails as one rank would.
    me.failure = e.what();
    emit({.kind = Event::Kind::failed, .text = me.failure});
  }
  me.note = jobs.note();

  if (!team.root()) {
    me.wall_s = since(start);
    team.post(to_text(me));
    if (every_rank_waits)
      for (int j = 0; j < n; ++j)
        if (!jobs.stored(j)) (void)FileLock::wait(jobs.lock_file(j));
    return result;
  }
  const auto t_wait = Clock::now();
  for (int j = 0; j < n; ++j) {
    poll();
    if (!jobs.stored(j)) (void)FileLock::wait(jobs.lock_file(j));  // its holder finishes or dies
  }
  me.wait_s = since(t_wait);
  // Every lock is free: the living ranks have posted their reports or are about to.
  const auto t_reports = Clock::now();
  while (since(t_reports) < report_wait_s) {
    const auto from = still_pending();
    if (from.empty()) break;
    if (listener.joinable()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } else if (auto m = team.receive(0.1, from)) {
      hear(*m);
    }
  }
  listener.end();
  me.wall_s = since(start);
  result.ranks = reports;
  result.ranks.push_back(me);
  std::sort(result.ranks.begin(), result.ranks.end(),
            [](const RankReport& a, const RankReport& b) { return a.rank < b.rank; });
  for (int r = 1; r < size; ++r)
    if (std::none_of(result.ranks.begin(), result.ranks.end(), [&](const RankReport& x) { return x.rank == r; }))
      result.silent_ranks.push_back(r);
  return result;
}

}  // namespace draftlab::dist
