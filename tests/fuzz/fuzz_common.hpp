#pragma once
// Shared by the fuzz targets (tests/fuzz/fuzz_*.cpp): a per-process scratch directory that the
// input bytes are written to (the loaders under test take paths), and the exception rule.
// The rule: an exception a loader documents (InputError, ConfigError, PluginError, or a plain
// std::runtime_error where the loader says so) is the loader refusing bad input, which is
// correct; anything else (std::bad_alloc, std::out_of_range, a YAML::Exception that escaped, a
// std::runtime_error subclass nobody documents) is a finding and aborts, so libFuzzer saves it.
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <initializer_list>
#include <vector>

#include "pdrnav/aiding/plugin_error.hpp"
#include "pdrnav/common/error.hpp"
#include "pdrnav/io/sensor_profile.hpp"

namespace pdrnav_fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "\n==FUZZ FINDING== %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// A check that must hold for every input (an oracle beyond "no crash").
inline void require(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

// mkdtemp under $TMPDIR (or /tmp), removed at exit. Per process: parallel fuzzing jobs
// (-jobs/-workers) and the CI's targets never share files.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/pdrnav-fuzz-XXXXXX";
    if (!::mkdtemp(tmpl.data())) finding("cannot create a scratch directory under " + tmpl);
    static std::string copy;
    copy = tmpl;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(copy, ec);
    });
    return tmpl;
  }();
  return dir;
}

// Writes the bytes to scratch_dir()/name (replacing it) and returns the path.
// The shipped sensor profiles of these names (config/sensors/NAME.yaml).
inline std::vector<pdrnav::SensorProfile> shipped_profiles(std::initializer_list<const char*> names) {
  std::vector<pdrnav::SensorProfile> v;
  for (const char* name : names)
    v.push_back(pdrnav::SensorProfile::load(std::string(PDRNAV_CONFIG_DIR) + "/sensors/" + name + ".yaml"));
  return v;
}

inline std::string write_file(const std::string& name, const void* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) finding("cannot write " + path);
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n <= 0) finding("short write to " + path);
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  ::close(fd);
  return path;
}

enum class Plain { allowed, not_allowed };

// Runs f(); returns "" if it returned, else the documented exception's what(). Anything
// undocumented is a finding. `plain`: whether a std::runtime_error of exactly that type is
// documented for this loader (e.g. resolve_stride_times_path, save_calibration).
template <class F>
std::string expect_documented(F&& f, Plain plain = Plain::not_allowed) {
  try {
    f();
    return {};
  } catch (const pdrnav::InputError& e) {
    return e.what();
  } catch (const pdrnav::ConfigError& e) {
    return e.what();
  } catch (const pdrnav::PluginError& e) {
    return e.what();
  } catch (const std::runtime_error& e) {
    if (plain == Plain::allowed && typeid(e) == typeid(std::runtime_error)) return e.what();
    finding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
  } catch (const std::exception& e) {
    finding(std::string("undocumented exception ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    finding("undocumented exception of a non-std type");
  }
}

}  // namespace pdrnav_fuzz
