#include "cramq/core/time.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace cramq {
namespace {

std::string format_seconds(bool negative, std::uint64_t magnitude) {
  // Round to milliseconds in integer arithmetic: a double would misprint large times. Rounding by
  // remainder, not by adding half a millisecond first, which would overflow near 2^64.
  const std::uint64_t millis = magnitude / 1'000'000 + (magnitude % 1'000'000 >= 500'000 ? 1 : 0);
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%s%llu.%03llus", negative ? "-" : "",
                static_cast<unsigned long long>(millis / 1000),
                static_cast<unsigned long long>(millis % 1000));
  return buffer;
}

}  // namespace

std::string format_time(TimeNs t) {
  const bool negative = t < 0;
  return format_seconds(negative,
                        negative ? 0 - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t));
}

std::string format_duration(std::uint64_t ns) {
  return format_seconds(false, ns);
}

namespace {

bool digit(char c) {
  return c >= '0' && c <= '9';
}

// The calendar and clock fields of a literal, with where each was read (for the diagnostics).
struct Fields {
  int year = 0;
  unsigned month = 0, day = 0;
  int hour = 0, minute = 0, second = 0;
  std::int64_t fraction_ns = 0;
  int offset_sign = 0, offset_hour = 0, offset_minute = 0;  // sign 0: `Z`
  std::size_t at_month = 0, at_day = 0, at_hour = 0, at_minute = 0, at_second = 0, at_offset = 0;
  std::size_t date_end = 0;
};

class LiteralScanner {
 public:
  explicit LiteralScanner(std::string_view text) : text_(text) {}

  WallTimeLiteral scan() {
    Fields f;
    f.year = number(4);
    expect('-');
    f.at_month = pos_;
    f.month = static_cast<unsigned>(two_digits("month"));
    expect('-');
    f.at_day = pos_;
    f.day = static_cast<unsigned>(two_digits("day"));
    f.date_end = pos_;
    expect('T');
    f.at_hour = pos_;
    f.hour = two_digits("hour");
    if (!failed() && !at(':')) fail("expected `:` and the minutes after the hour");
    ++pos_;
    f.at_minute = pos_;
    f.minute = two_digits("minute");
    if (!failed() && at(':')) {
      ++pos_;
      f.at_second = pos_;
      f.second = two_digits("second");
      if (!failed() && at('.')) {
        ++pos_;
        const std::size_t begin = pos_;
        while (pos_ < text_.size() && digit(text_[pos_])) ++pos_;
        const std::size_t n = pos_ - begin;
        if (n == 0) {
          fail("expected the digits of the fraction of a second after `.`");
        } else if (n > 9) {
          fail_at(begin, pos_, "more than 9 digits of a second's fraction (nanoseconds are the finest unit)");
        } else {
          for (std::size_t i = begin; i < pos_; ++i) f.fraction_ns = f.fraction_ns * 10 + (text_[i] - '0');
          for (std::size_t i = n; i < 9; ++i) f.fraction_ns *= 10;
        }
      }
    }
    if (!failed()) zone(f);
    if (failed()) {
      skip_rest();
      out_.length = pos_;
      return out_;
    }
    out_.length = pos_;
    check(f);
    return out_;
  }

 private:
  bool failed() const { return !out_.error.empty(); }
  bool at(char c) const { return pos_ < text_.size() && text_[pos_] == c; }

  void fail_at(std::size_t begin, std::size_t end, std::string why) {
    if (failed()) return;
    out_.error = std::move(why);
    // At the end of the text (`2026-12-17T14`) the part is empty: the place where it is missing.
    out_.error_begin = std::min(begin, text_.size());
    out_.error_end = std::min(std::max(end, begin + 1), text_.size());
  }
  void fail(std::string why) { fail_at(pos_, pos_ + 1, std::move(why)); }

  int number(std::size_t digits) {
    int v = 0;
    for (std::size_t i = 0; i < digits && !failed(); ++i, ++pos_) {
      if (!(pos_ < text_.size() && digit(text_[pos_]))) {
        fail("expected a digit");
        return 0;
      }
      v = v * 10 + (text_[pos_] - '0');
    }
    return v;
  }
  int two_digits(const char* what) {
    if (failed()) return 0;
    if (!(pos_ + 1 < text_.size() && digit(text_[pos_]) && digit(text_[pos_ + 1]))) {
      fail(std::string("expected two digits of the ") + what);
      return 0;
    }
    return number(2);
  }
  void expect(char c) {
    if (failed()) return;
    if (!at(c)) {
      fail(std::string("expected `") + c + "`");
      return;
    }
    ++pos_;
  }

  void zone(Fields& f) {
    f.at_offset = pos_;
    if (at('Z')) {
      ++pos_;
      return;
    }
    if (at('+') || at('-')) {
      f.offset_sign = at('+') ? 1 : -1;
      ++pos_;
      f.offset_hour = two_digits("offset's hours");
      if (!failed() && !at(':')) fail("expected `:` and the offset's minutes (`+01:00`)");
      ++pos_;
      f.offset_minute = two_digits("offset's minutes");
      return;
    }
    fail_at(0, pos_, "no time zone: end it with `Z` (UTC) or an offset such as `+01:00`");
  }

  // After a malformed part, the rest of what still looks like the literal, so that lexing resumes after
  // it rather than inside it.
  void skip_rest() {
    pos_ = std::max(pos_, out_.error_end);
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      const bool sign = (c == '+' || c == '-') && pos_ + 1 < text_.size() && digit(text_[pos_ + 1]);
      if (!(digit(c) || c == ':' || c == '.' || c == 'T' || c == 'Z' || sign)) break;
      ++pos_;
    }
    pos_ = std::min(pos_, text_.size());
  }

  void check(const Fields& f) {
    using namespace std::chrono;
    auto range = [&](std::size_t at, int v, int max, const char* what) {
      if (v > max)
        fail_at(at, at + 2,
                std::string(what) + " " + std::to_string(v) + " is out of range (00 to " +
                    std::to_string(max) + ")");
    };
    const year_month ym{year{f.year}, month{f.month}};
    if (!ym.month().ok()) {
      fail_at(f.at_month, f.at_month + 2, "month " + std::to_string(f.month) + " does not exist");
    } else if (!(ym / day{f.day}).ok()) {
      const unsigned days_in_month = static_cast<unsigned>((ym / std::chrono::last).day());
      fail_at(f.at_day, f.at_day + 2,
              std::string(text_.substr(0, f.date_end)) + " is not a date (that month has " +
                  std::to_string(days_in_month) + " days)");
    }
    range(f.at_hour, f.hour, 23, "hour");
    range(f.at_minute, f.minute, 59, "minute");
    if (f.at_second) range(f.at_second, f.second, 59, "second");
    if (f.offset_sign) {
      range(f.at_offset + 1, f.offset_hour, 23, "offset hour");
      range(f.at_offset + 4, f.offset_minute, 59, "offset minute");
    }
    if (failed()) return;
    const sys_days date{ym / day{f.day}};
    const std::int64_t offset = f.offset_sign * (f.offset_hour * 3600 + f.offset_minute * 60);
    // Years 0000 to 9999 in seconds fit easily; the nanoseconds may not.
    const std::int64_t seconds = static_cast<std::int64_t>(date.time_since_epoch().count()) * 86400 +
                                 f.hour * 3600 + f.minute * 60 + f.second - offset;
    std::int64_t ns = 0;
    if (__builtin_mul_overflow(seconds, std::int64_t{1'000'000'000}, &ns) ||
        __builtin_add_overflow(ns, f.fraction_ns, &ns)) {
      fail_at(0, out_.length, "outside the wall-clock times cramq holds (1677-09-21 to 2262-04-11)");
      return;
    }
    out_.unix_ns = ns;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  WallTimeLiteral out_;
};

}  // namespace

std::string format_wall_time(WallTimeNs unix_ns) {
  using namespace std::chrono;
  // Whole seconds and the nanoseconds past them (floored, so that the fraction is never negative):
  // the day of the earliest times (1677) is before int64 nanoseconds' range, so the calendar works in
  // seconds.
  std::int64_t whole = unix_ns / kNanosPerSecond;
  std::int64_t fraction = unix_ns % kNanosPerSecond;
  if (fraction < 0) {
    whole -= 1;
    fraction += kNanosPerSecond;
  }
  const sys_seconds t{seconds{whole}};
  const sys_days date = floor<days>(t);
  const year_month_day ymd{date};
  const hh_mm_ss<seconds> clock{t - date};
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%04d-%02u-%02uT%02d:%02d:%02d", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()),
                static_cast<int>(clock.hours().count()), static_cast<int>(clock.minutes().count()),
                static_cast<int>(clock.seconds().count()));
  std::string s = buffer;
  if (fraction != 0) {
    std::snprintf(buffer, sizeof buffer, ".%09lld", static_cast<long long>(fraction));
    std::string digits = buffer;
    while (digits.back() == '0') digits.pop_back();
    s += digits;
  }
  return s + "Z";
}

bool starts_wall_time(std::string_view t) {
  return t.size() >= 11 && digit(t[0]) && digit(t[1]) && digit(t[2]) && digit(t[3]) && t[4] == '-' &&
         digit(t[5]) && digit(t[6]) && t[7] == '-' && digit(t[8]) && digit(t[9]) && t[10] == 'T';
}

WallTimeLiteral parse_wall_time(std::string_view text) {
  return LiteralScanner(text).scan();
}

}  // namespace cramq
