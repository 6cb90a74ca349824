#include <dlfcn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "harness/fields/codecs.h"

namespace lumiflow::harness {
namespace {

// The plugin lives beside the executable (the build puts both in build/bin).
std::filesystem::path plugin_path() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::path(".") : exe.parent_path()) / "liblumiflow_field_codecs.so";
}

// The plugin's own table, loaded into this process; nullptr with `problem` set when it cannot be.
const FieldCodecs* load_plugin(std::string& problem) {
  const std::filesystem::path path = plugin_path();
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept loaded for the process
  if (!handle) {
    problem = std::string("cannot load ") + path.string() + ": " + ::dlerror();
    return nullptr;
  }
  using Entry = const FieldCodecs* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "lumiflow_field_codecs"));
  if (!entry) {
    problem = path.string() + " has no lumiflow_field_codecs";
    return nullptr;
  }
  const FieldCodecs* c = entry();
  if (!c || c->version != kFieldCodecsVersion) {
    problem = path.string() + " is of another lumiflow build";
    return nullptr;
  }
  return c;
}

// The plugin loaded into this process on first use, once.
const FieldCodecs* loaded_plugin(std::string* why) {
  static std::once_flag once;
  static const FieldCodecs* codecs = nullptr;
  static std::string problem;
  std::call_once(once, [] { codecs = load_plugin(problem); });
  if (!codecs && why) *why = problem;
  return codecs;
}

// The threads of this process (/proc/self/status), 0 when it cannot tell.
int threads_of_this_process() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("Threads:", 0) == 0) return std::atoi(line.c_str() + 8);
  return 0;
}

// What the plugin offers, as a child process that loads it finds. Loading it here would start
// the threads of its libraries (log4cplus, under OpenVDB, starts four), and the parent of `run
// --jobs` (harness/parallel_runner.h), which validates every spec (and so asks whether EXR and
// VDB are built) before it forks its workers, must keep one thread. The child costs what
// loading costs (about 70 ms); a worker loads the plugin when it first writes such a field.
struct Offer {
  bool loaded = false;
  bool has_exr = false, has_vdb = false;
  std::string problem;
};

std::optional<Offer> offer_found_by_a_child() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return std::nullopt;
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::string problem;
    const FieldCodecs* c = load_plugin(problem);
    const std::string answer = c ? std::string("1") + (c->has_exr ? "1" : "0") + (c->has_vdb ? "1" : "0") : "0" + problem;
    for (std::size_t at = 0; at < answer.size();) {
      const ssize_t n = ::write(fds[1], answer.data() + at, answer.size() - at);
      if (n <= 0) break;
      at += static_cast<std::size_t>(n);
    }
    // Not exit(): this process's static objects and exit handlers are its parent's to run.
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string answer;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || answer.empty()) return std::nullopt;
  Offer offer;
  offer.loaded = answer[0] == '1' && answer.size() == 3;
  if (offer.loaded) {
    offer.has_exr = answer[1] == '1';
    offer.has_vdb = answer[2] == '1';
  } else {
    offer.problem = answer.substr(1);
  }
  return offer;
}

// The encoders of the table handed out before the plugin is loaded: they load it.
std::string encode_exr_on_first_use(const Image& image, const Image& variance,
                                     const std::map<std::string, std::string>& attributes) {
  std::string why;
  const FieldCodecs* c = loaded_plugin(&why);
  if (!c) throw std::runtime_error(why);
  return c->encode_exr(image, variance, attributes);
}

std::string encode_vdb_on_first_use(const GridFrame& frame) {
  std::string why;
  const FieldCodecs* c = loaded_plugin(&why);
  if (!c) throw std::runtime_error(why);
  return c->encode_vdb(frame);
}

}  // namespace

// A process with one thread learns what the plugin offers from a child and loads the plugin
// only when it encodes; a process that already runs threads loads it at once.
const FieldCodecs* field_codecs(std::string* why) {
  static std::once_flag once;
  static FieldCodecs on_first_use{kFieldCodecsVersion, false, false, &encode_exr_on_first_use, &encode_vdb_on_first_use};
  static const FieldCodecs* codecs = nullptr;
  static std::string problem;
  std::call_once(once, [] {
    if (std::error_code ec; !std::filesystem::exists(plugin_path(), ec)) {
      problem = "cannot load " + plugin_path().string() + ": no such file (build the target lumiflow_field_codecs)";
      return;
    }
    const std::optional<Offer> offer = threads_of_this_process() == 1 ? offer_found_by_a_child() : std::nullopt;
    if (!offer) {
      codecs = loaded_plugin(&problem);
      return;
    }
    if (!offer->loaded) {
      problem = offer->problem;
      return;
    }
    on_first_use.has_exr = offer->has_exr;
    on_first_use.has_vdb = offer->has_vdb;
    codecs = &on_first_use;
  });
  if (!codecs && why) *why = problem;
  return codecs;
}

}  // namespace lumiflow::harness
