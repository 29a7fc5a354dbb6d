// The files a piece of code (or a process it starts) opens in a folder, counted with inotify:
// each open of a file in the folder is one IN_OPEN event. The closes are watched too: inotify
// merges an event into the identical one before it while unread, so two opens of a file in a row
// would count once without the close between them.
#pragma once

#include <catch2/catch.hpp>

#include <sys/inotify.h>
#include <unistd.h>

#include <climits>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace dem::testing {

// The files of `dir` opened while `body` ran, with the number of opens of each.
inline std::map<std::string, int> opens_during(const std::filesystem::path& dir, const std::function<void()>& body) {
  const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  REQUIRE(fd >= 0);
  REQUIRE(inotify_add_watch(fd, dir.c_str(), IN_OPEN | IN_CLOSE) >= 0);
  body();
  std::map<std::string, int> opened;
  alignas(inotify_event) char buf[64 * (sizeof(inotify_event) + NAME_MAX + 1)];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
    for (char* p = buf; p < buf + n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(p);
      if (e->len > 0 && (e->mask & IN_OPEN) && !(e->mask & IN_ISDIR)) ++opened[e->name];
      p += sizeof(inotify_event) + e->len;
    }
  ::close(fd);
  return opened;
}

}  // namespace dem::testing
