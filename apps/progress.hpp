#pragma once
/// A progress report on stderr: a redrawn bar on a terminal, a plain line every ~10% (or
/// 10 s) otherwise, nothing when quiet. No Debian C++ package does this.
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace podia {

class Progress {
 public:
  Progress(std::int64_t total, bool quiet, std::int64_t already = 0)
      : total_(total), done_(already), start_done_(already), quiet_(quiet), tty_(isatty(fileno(stderr))) {}

  void advance(std::int64_t n) {
    done_ += n;
    if (quiet_) return;
    const double el = elapsed();
    const bool last = done_ >= total_;
    if (tty_) {
      if (!last && el - last_draw_ < 0.1) return;
      last_draw_ = el;
      const int width = 30;
      const int fill = total_ ? int(width * double(done_) / double(total_)) : width;
      std::fprintf(stderr, "\r[%s%s] %lld/%lld runs  %s", std::string(std::size_t(fill), '#').c_str(),
                   std::string(std::size_t(width - fill), '.').c_str(), (long long)done_, (long long)total_,
                   rate_text(el).c_str());
      if (last) std::fputc('\n', stderr);
    } else {
      const std::int64_t decile = total_ ? done_ * 10 / total_ : 10;
      if (!last && decile == last_decile_ && el - last_draw_ < 10) return;
      last_decile_ = decile;
      last_draw_ = el;
      std::fprintf(stderr, "podia sweep: %lld/%lld runs  %s\n", (long long)done_, (long long)total_,
                   rate_text(el).c_str());
    }
    std::fflush(stderr);
  }
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::string rate_text(double el) const {
    const double rate = el > 0 ? double(done_ - start_done_) / el : 0;
    const double eta = rate > 0 ? double(total_ - done_) / rate : 0;
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.0f runs/s  ETA %.0f s ", rate, eta);
    return buf;
  }
  std::int64_t total_, done_, start_done_;
  bool quiet_, tty_;
  double last_draw_ = -1;
  std::int64_t last_decile_ = -1;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace podia
