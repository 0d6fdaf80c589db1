#include "draftlab/msi/parser.hpp"

#include <cstdio>

namespace draftlab::msi {

std::uint64_t Counts::rejected_total() const {
  std::uint64_t n = 0;
  for (auto r : rejected) n += r;
  return n;
}

Parser::Parser(std::unique_ptr<LineFormat> format)
    : format_(std::move(format)),
      framing_(format_->framing()),
      state_(framing_.start ? State::hunting : State::in_line) {}

Parser::Parser(std::string_view format_name, FormatOptions options) : Parser(make_format(format_name, options)) {}

namespace {

bool printable(std::uint8_t b) { return b >= 0x20 && b <= 0x7E; }

std::string hex(std::uint8_t b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", b);
  return buf;
}

}  // namespace

Outcome Parser::reject(RejectReason reason, std::string detail, std::string raw) {
  return Rejected{reason, std::move(detail), std::move(raw), 0, 0};
}

// Every outcome passes here: numbered, counted, and the first after a (re)start discarded.
Outcome Parser::count(Outcome&& outcome, bool is_line) {
  ++counts_.lines;
  auto stamp = [&](auto& o) {
    o.line = counts_.lines;
    o.end_offset = offset_;
  };
  std::visit(stamp, outcome);
  if (discard_next_ && is_line) {
    discard_next_ = false;
    std::string was = std::holds_alternative<Reading>(outcome)
                          ? "would have been a reading"
                          : "was " + std::string(to_string(std::get<Rejected>(outcome).reason));
    std::string raw = std::visit([](auto& o) { return std::move(o.raw); }, outcome);
    Rejected r{RejectReason::first_line, "first line after the stream started (" + was + ")", std::move(raw),
               counts_.lines, offset_};
    outcome = std::move(r);
  }
  if (std::holds_alternative<Reading>(outcome))
    ++counts_.readings;
  else
    ++counts_.rejected[static_cast<int>(std::get<Rejected>(outcome).reason)];
  return std::move(outcome);
}

Outcome Parser::complete(std::string raw, std::string_view content) {
  // Non-printable bytes are never part of any format's content; a trailing CR before LF is
  // framing, which the format checks itself.
  std::string_view checked = content;
  if (framing_.end == '\n' && !checked.empty() && checked.back() == '\r') checked.remove_suffix(1);
  for (char c : checked)
    if (!printable(static_cast<std::uint8_t>(c)))
      return reject(RejectReason::stray_byte, "byte " + hex(static_cast<std::uint8_t>(c)) + " in the line", std::move(raw));
  auto parsed = format_->parse(content);
  if (auto* r = std::get_if<Refusal>(&parsed)) return reject(r->reason, std::move(r->detail), std::move(raw));
  const auto& p = std::get<Parsed>(parsed);
  Reading reading;
  reading.kN = p.displayed * kN_per_unit(p.unit);
  reading.mode = p.mode;
  reading.displayed = p.displayed;
  reading.unit = p.unit;
  reading.raw = std::move(raw);
  return reading;
}

std::optional<Outcome> Parser::push(std::uint8_t byte) {
  ++offset_;
  ++counts_.bytes;
  const bool framed = framing_.start.has_value();
  const bool was_after_end = after_end_;
  after_end_ = false;
  switch (state_) {
    case State::hunting: {
      if (byte == *framing_.start) {
        std::optional<Outcome> stray;
        if (!buffer_.empty()) {
          --offset_;  // the stray bytes end before this start byte
          std::string detail = std::to_string(buffer_.size()) + " bytes between frames";
          stray = count(reject(RejectReason::stray_byte, std::move(detail), std::move(buffer_)), false);
          ++offset_;
        }
        buffer_.assign(1, static_cast<char>(byte));
        state_ = State::in_line;
        return stray;
      }
      if (was_after_end && framing_.trailer && byte == *framing_.trailer) {
        after_end_ = false;
        return std::nullopt;
      }
      buffer_ += static_cast<char>(byte);
      if (buffer_.size() > framing_.max_length) {
        std::string raw = std::move(buffer_);
        buffer_.clear();
        return count(reject(RejectReason::stray_byte, std::to_string(raw.size()) + " bytes between frames", std::move(raw)),
                     false);
      }
      return std::nullopt;
    }
    case State::in_line: {
      if (framed && byte == *framing_.start) {
        --offset_;
        auto partial = count(reject(RejectReason::partial, "a new frame began before this one ended", std::move(buffer_)));
        ++offset_;
        buffer_.assign(1, static_cast<char>(byte));
        return partial;
      }
      buffer_ += static_cast<char>(byte);
      if (byte == framing_.end) {
        std::string raw = std::move(buffer_);
        buffer_.clear();
        std::string_view content(raw);
        if (framed) content.remove_prefix(1);
        content.remove_suffix(1);
        std::string content_copy(content);
        state_ = framed ? State::hunting : State::in_line;
        after_end_ = true;
        return count(complete(std::move(raw), content_copy));
      }
      if (buffer_.size() > framing_.max_length + (framed ? 1 : 0)) {
        std::string raw = std::move(buffer_);
        buffer_.clear();
        state_ = State::discarding;
        return count(reject(RejectReason::too_long, "no line end within " + std::to_string(framing_.max_length) + " bytes",
                            std::move(raw)));
      }
      return std::nullopt;
    }
    case State::discarding: {
      if (byte == framing_.end) {
        state_ = framed ? State::hunting : State::in_line;
        after_end_ = true;
      } else if (framed && byte == *framing_.start) {
        buffer_.assign(1, static_cast<char>(byte));
        state_ = State::in_line;
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

void Parser::feed(std::span<const std::uint8_t> bytes, const std::function<void(Outcome&&)>& sink) {
  for (auto b : bytes)
    if (auto o = push(b)) sink(std::move(*o));
}

void Parser::feed(std::string_view bytes, const std::function<void(Outcome&&)>& sink) {
  feed(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), sink);
}

std::optional<Outcome> Parser::finish() {
  std::optional<Outcome> out;
  if (!buffer_.empty()) {
    const char* what = state_ == State::hunting ? "bytes between frames at the end of the stream"
                                                : "the stream ended before the line did";
    const bool hunting = state_ == State::hunting;
    out = count(reject(hunting ? RejectReason::stray_byte : RejectReason::partial, what, std::move(buffer_)), !hunting);
  }
  buffer_.clear();
  state_ = framing_.start ? State::hunting : State::in_line;
  after_end_ = false;
  return out;
}

std::optional<Outcome> Parser::restart() {
  auto out = finish();
  discard_next_ = true;
  return out;
}

}  // namespace draftlab::msi
