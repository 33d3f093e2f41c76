// Runs a program for an end-to-end test, its stdout and stderr captured or thrown away. Every wait
// has a deadline; a child still running at the end is killed, so no test can hang on it, and the
// kernel kills it if the test itself dies, so that no server is left holding a port. That signal
// follows the thread that started the child: start it from the test's own thread.
#pragma once

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace ugvwatch::testing {

class ChildProcess {
 public:
  // `discard` for a child whose output nobody reads (a fake camera): a full pipe would block it.
  enum class Output { capture, discard };

  // argv[0] is looked up on PATH unless it holds a '/'. started() is false when it cannot be run.
  explicit ChildProcess(std::vector<std::string> argv, Output output = Output::capture) {
    captured_ = output == Output::capture;
    int out[2] = {-1, -1};
    int err[2] = {-1, -1};
    int exec_error[2] = {-1, -1};
    const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
    const auto close_all = [&] {
      for (const int fd : {null, out[0], out[1], err[0], err[1], exec_error[0], exec_error[1]})
        if (fd >= 0) ::close(fd);
    };
    if ((captured_ && (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0)) ||
        pipe2(exec_error, O_CLOEXEC) != 0) {
      close_all();
      return;
    }
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // Between fork and exec only async-signal-safe calls: the test's other threads may hold locks.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);  // the test died before prctl took effect
      ::dup2(null, STDIN_FILENO);
      ::dup2(captured_ ? out[1] : null, STDOUT_FILENO);
      ::dup2(captured_ ? err[1] : null, STDERR_FILENO);
      ::execvp(args[0], args.data());
      const int error = errno;
      [[maybe_unused]] const auto written = ::write(exec_error[1], &error, sizeof error);
      ::_exit(127);
    }
    for (const int fd : {null, out[1], err[1], exec_error[1]})
      if (fd >= 0) ::close(fd);
    out_fd_ = out[0];
    err_fd_ = err[0];
    // The write end closes on a successful exec; an errno arriving instead means there was none.
    int error = 0;
    ssize_t n = 0;
    do {
      n = ::read(exec_error[0], &error, sizeof error);
    } while (n < 0 && errno == EINTR);
    ::close(exec_error[0]);
    if (pid_ > 0 && n > 0) {
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
    }
  }

  ~ChildProcess() {
    kill();
    if (out_fd_ >= 0) ::close(out_fd_);
    if (err_fd_ >= 0) ::close(err_fd_);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  [[nodiscard]] bool started() const { return pid_ > 0; }
  [[nodiscard]] pid_t pid() const { return pid_; }

  // True while the process runs (false once it exited or was killed).
  bool running() {
    if (pid_ <= 0 || exited_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) exited_ = true;
    return !exited_;
  }

  // E.g. SIGSTOP freezes the process (a device that stops answering), SIGCONT thaws it.
  void signal(int number) {
    if (pid_ > 0 && !exited_) ::kill(pid_, number);
  }

  // SIGKILL, as in a crash or a power cut; returns once the process is gone.
  void kill() {
    if (pid_ <= 0 || exited_) return;
    ::kill(pid_, SIGKILL);
    reap();
  }

  // Reads until stderr contains `text` or the timeout passes; true if it appeared.
  bool wait_for_stderr(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (stderr_.find(text) == std::string::npos) {
      if (!pump(deadline)) return stderr_.find(text) != std::string::npos;
    }
    return true;
  }

  // Reads until stdout contains `text` or the timeout passes; true if it appeared.
  bool wait_for_stdout(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (stdout_.find(text) == std::string::npos) {
      if (!pump(deadline)) return stdout_.find(text) != std::string::npos;
    }
    return true;
  }

  // Reads what has arrived until `duration` passed (the child goes on running).
  void read_for(std::chrono::milliseconds duration) {
    const auto deadline = std::chrono::steady_clock::now() + duration;
    while (pump(deadline)) {
    }
  }

  // Reads all output until the child closes it and exits; its exit code, or -1 on timeout
  // (then it is killed) or when it died of a signal.
  int finish(std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return -1;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (out_fd_ >= 0 || err_fd_ >= 0)
      if (!pump(deadline)) break;
    if (out_fd_ >= 0 || err_fd_ >= 0) {
      kill();
      return -1;
    }
    if (!captured_) {
      // No end of output to wait for: the exit itself, polled.
      while (running() && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (running()) {
        kill();
        return -1;
      }
    }
    reap();
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

  [[nodiscard]] const std::string& out() const { return stdout_; }
  [[nodiscard]] const std::string& err() const { return stderr_; }

 private:
  // One round of reading; false when the deadline passed or both streams are closed.
  bool pump(std::chrono::steady_clock::time_point deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    std::array<pollfd, 2> fds{pollfd{out_fd_, POLLIN, 0}, pollfd{err_fd_, POLLIN, 0}};
    if (out_fd_ < 0 && err_fd_ < 0) return false;
    if (poll(fds.data(), fds.size(), static_cast<int>(left.count())) <= 0) return false;
    read_from(fds[0], out_fd_, stdout_);
    read_from(fds[1], err_fd_, stderr_);
    return true;
  }

  void reap() {
    if (pid_ <= 0 || exited_) return;
    ::waitpid(pid_, &status_, 0);
    exited_ = true;
  }

  static void read_from(const pollfd& entry, int& fd, std::string& into) {
    if (fd < 0 || entry.revents == 0) return;
    std::array<char, 4096> buffer{};
    const auto n = ::read(fd, buffer.data(), buffer.size());
    if (n > 0) {
      into.append(buffer.data(), static_cast<std::size_t>(n));
    } else {
      ::close(fd);
      fd = -1;
    }
  }

  pid_t pid_ = -1;
  bool captured_ = false;
  bool exited_ = false;
  int status_ = 0;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::string stdout_;
  std::string stderr_;
};

}  // namespace ugvwatch::testing
