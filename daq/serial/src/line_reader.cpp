#include "draftlab/serial/line_reader.hpp"

#include <unistd.h>

#include <boost/asio/buffer.hpp>
#include <boost/asio/error.hpp>
#include <stdexcept>
#include <utility>

namespace draftlab::serial {

namespace {
int checked_dup(int fd) {
  const int copy = ::dup(fd);
  if (copy < 0) throw std::runtime_error("cannot duplicate descriptor " + std::to_string(fd));
  return copy;
}
}  // namespace

LineReader::LineReader(boost::asio::io_context& io, int fd, LineHandler on_line, EndHandler on_end)
    : in_(io), on_line_(std::move(on_line)), on_end_(std::move(on_end)) {
  const int copy = checked_dup(fd);
  boost::system::error_code ec;
  in_.assign(copy, ec);
  if (!ec) in_.non_blocking(true, ec);
  if (ec) {
    ::close(copy);
    throw std::runtime_error("standard input cannot be read for commands (" + ec.message() +
                             "); use a terminal or a pipe");
  }
}

void LineReader::start() { read_more(); }

void LineReader::stop() {
  stopped_ = true;
  boost::system::error_code ignored;
  in_.close(ignored);
}

void LineReader::read_more() {
  in_.async_read_some(boost::asio::buffer(buffer_), [this](const boost::system::error_code& ec, std::size_t n) {
    if (stopped_ || ec == boost::asio::error::operation_aborted) return;
    pending_.append(buffer_.data(), n);
    for (auto nl = pending_.find('\n'); nl != std::string::npos; nl = pending_.find('\n')) {
      const std::string line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      on_line_(line);
      if (stopped_) return;
    }
    if (ec) {
      if (!pending_.empty()) on_line_(std::exchange(pending_, {}));
      if (!stopped_) on_end_();
      return;
    }
    read_more();
  });
}

}  // namespace draftlab::serial
