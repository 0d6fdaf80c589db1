#pragma once
// Operator commands from stdin on the logger's own io_context, so typing "next" and reading
// the port never race: one line at a time to a callback, then end of input.
#include <boost/asio/io_context.hpp>
#include <boost/asio/posix/stream_descriptor.hpp>
#include <array>
#include <functional>
#include <string>

namespace draftlab::serial {

class LineReader {
 public:
  using LineHandler = std::function<void(const std::string&)>;
  using EndHandler = std::function<void()>;
  // fd is duplicated; the original stays open. Throws std::runtime_error when fd cannot be
  // watched (a regular file: epoll refuses those).
  LineReader(boost::asio::io_context& io, int fd, LineHandler on_line, EndHandler on_end);
  void start();
  void stop();

 private:
  void read_more();

  boost::asio::posix::stream_descriptor in_;
  LineHandler on_line_;
  EndHandler on_end_;
  std::array<char, 1024> buffer_{};
  std::string pending_;
  bool stopped_ = false;
};

}  // namespace draftlab::serial
