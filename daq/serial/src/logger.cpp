#include "draftlab/serial/logger.hpp"
#include "draftlab/serial/stream_health.hpp"

#include <boost/asio/error.hpp>
#include <csignal>
#include <utility>

namespace draftlab::serial {

namespace asio = boost::asio;

Logger::Logger(asio::io_context& io, LoggerOptions options, Ingest& ingest, OpenPort port)
    : io_(io),
      options_(std::move(options)),
      ingest_(ingest),
      port_(io, port.release()),
      tick_timer_(io),
      commit_timer_(io),
      reopen_timer_(io),
      duration_timer_(io),
      status_timer_(io),
      signals_(io),
      watchdog_(options_.watchdog),
      backoff_(options_.backoff_initial, options_.backoff_max),
      pacer_(options_.commit_interval) {}

void Logger::start() {
  if (options_.handle_signals) {
    signals_.add(SIGINT);
    signals_.add(SIGTERM);
    signals_.add(SIGHUP);
    signals_.async_wait([this](const boost::system::error_code& ec, int signo) {
      if (ec) return;
      stop_signal_ = signo;
      stop(StopReason::signal);
    });
  }
  // Whatever queued while the caller set up (opening the store can take a while) would
  // carry this moment as its arrival time: it is dropped, and the stream starts here.
  discard_pending_input(port_.native_handle());
  watchdog_.start(SteadyClock::now());
  read_more();
  schedule_tick();
  schedule_commit(pacer_.next_delay());
  if (options_.on_status) schedule_status();
  if (options_.duration) {
    duration_timer_.expires_after(*options_.duration);
    duration_timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec) stop(StopReason::duration);
    });
  }
}

void Logger::stop(StopReason reason) {
  if (stopped_) return;
  stopped_ = true;
  stop_reason_ = reason;
  boost::system::error_code ignored;
  port_.close(ignored);
  tick_timer_.cancel();
  commit_timer_.cancel();
  reopen_timer_.cancel();
  duration_timer_.cancel();
  status_timer_.cancel();
  signals_.cancel(ignored);
  commit_now();
  if (options_.on_stop) options_.on_stop();
}

SystemTime Logger::to_system(SteadyTime t) const {
  const auto steady_now = SteadyClock::now();
  const auto system_now = std::chrono::system_clock::now();
  return system_now - std::chrono::duration_cast<std::chrono::system_clock::duration>(steady_now - t);
}

void Logger::publish(const std::vector<WatchdogEvent>& events) {
  for (const auto& e : events) ingest_.record(e, to_system(e.at), to_system(e.since));
}

void Logger::record_event(const WatchdogEvent& event) { publish({event}); }

void Logger::read_more() {
  port_.async_read_some(asio::buffer(buffer_),
                        [this](const boost::system::error_code& ec, std::size_t n) { on_read(ec, n); });
}

void Logger::on_read(const boost::system::error_code& ec, std::size_t n) {
  if (stopped_ || ec == asio::error::operation_aborted) return;
  if (ec) {
    // EOF (a pty whose master closed) and EIO (a USB adapter pulled out) both mean the
    // descriptor is dead; holding it would keep the old name busy (msi-protocol.md 4.1).
    vanished(ec == asio::error::eof ? "end of stream" : ec.message());
    return;
  }
  const SteadyTime steady = SteadyClock::now();
  const SystemTime received = std::chrono::system_clock::now();
  for (const LineOutcome& line : ingest_.feed(buffer_.data(), n, received)) {
    if (line.rejected) {
      ++rejected_;
    } else {
      ++readings_;
      last_value_ = line.value;
    }
    publish(observe(watchdog_, steady, line));
  }
  read_more();
}

void Logger::vanished(const std::string& why) {
  boost::system::error_code ignored;
  port_.close(ignored);
  publish(watchdog_.on_vanished(SteadyClock::now(), options_.path + ": " + why));
  // The event is worth a commit of its own: the device going away is when power often goes too.
  commit_now();
  if (stopped_) return;
  backoff_.reset();
  schedule_reopen();
}

void Logger::schedule_reopen() {
  reopen_timer_.expires_after(backoff_.next());
  reopen_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (!ec && !stopped_) try_reopen();
  });
}

void Logger::try_reopen() {
  try {
    OpenPort port = open_port(options_.path, options_.line);
    port_.assign(port.release());
  } catch (const PortError& e) {
    last_reopen_error_ = e.what();
    schedule_reopen();
    return;
  }
  const SteadyTime now = SteadyClock::now();
  ingest_.reopened(to_system(now));
  publish(watchdog_.on_back(now, "reopened " + options_.path));
  read_more();
}

void Logger::schedule_tick() {
  tick_timer_.expires_after(options_.tick);
  tick_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopped_) return;
    publish(watchdog_.on_tick(SteadyClock::now()));
    schedule_tick();
  });
}

void Logger::commit_now() {
  const auto t0 = SteadyClock::now();
  try {
    ingest_.commit();
  } catch (const std::exception& e) {
    if (failure_.empty()) failure_ = e.what();
    stop(StopReason::failed);  // no-op when already stopping
    return;
  }
  pacer_.took(SteadyClock::now() - t0);
}

void Logger::schedule_commit(SteadyClock::duration delay) {
  commit_timer_.expires_after(delay);
  commit_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopped_) return;
    commit_now();
    if (stopped_) return;
    // Measured from this commit's deadline, not its end, so a slow commit does not push
    // every later one back.
    schedule_commit(commit_timer_.expiry() + pacer_.next_delay() - SteadyClock::now());
  });
}

void Logger::schedule_status() {
  status_timer_.expires_after(options_.status_every);
  status_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || stopped_) return;
    options_.on_status();
    schedule_status();
  });
}

}  // namespace draftlab::serial
