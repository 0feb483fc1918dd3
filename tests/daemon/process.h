// Test helper: run a binary as a child process with stderr/stdout to files, signal it, wait
// for it with a deadline (tests never hang on a child).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace pt_test {

class Child {
public:
    // extra_env: "NAME=value" entries added to (or replacing) this process's environment.
    Child(const std::vector<std::string>& argv, const std::string& log_path,
          const std::vector<std::string>& extra_env = {})
        : log_(log_path) {
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        std::vector<std::string> env_strings;
        for (char** e = environ; *e; ++e) {
            const std::string kv = *e;
            bool replaced = false;
            for (const auto& x : extra_env)
                replaced = replaced || kv.compare(0, x.find('=') + 1, x, 0, x.find('=') + 1) == 0;
            if (!replaced) env_strings.push_back(kv);
        }
        env_strings.insert(env_strings.end(), extra_env.begin(), extra_env.end());
        std::vector<char*> env;
        for (auto& e : env_strings) env.push_back(e.data());
        env.push_back(nullptr);
        if (posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), env.data()) != 0) pid_ = -1;
        posix_spawn_file_actions_destroy(&fa);
    }
    ~Child() {
        if (running()) {
            ::kill(pid_, SIGKILL);
            wait(5.0);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    bool started() const { return pid_ > 0; }
    bool running() const { return pid_ > 0 && !exited_; }
    void signal(int sig) {
        if (running()) ::kill(pid_, sig);
    }
    // Exit code (or 128 + signal); -1 when still running after timeout_s.
    int wait(double timeout_s) {
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        while (!exited_) {
            int status = 0;
            const pid_t r = ::waitpid(pid_, &status, WNOHANG);
            if (r == pid_) {
                exited_ = true;
                code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
                break;
            }
            if (std::chrono::steady_clock::now() > end) return -1;
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return code_;
    }
    std::string log() const {
        std::ifstream in(log_);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    // Waits until the log matches re (first group as int), or returns -1 after timeout_s.
    int wait_log_int(const std::string& re, double timeout_s) {
        const std::regex rx(re);
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        while (std::chrono::steady_clock::now() < end) {
            std::smatch m;
            const std::string text = log();
            if (std::regex_search(text, m, rx)) return std::stoi(m[1].str());
            if (!running() || wait(0) >= 0) return -1;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return -1;
    }
    pid_t pid() const { return pid_; }
    // Waits until the log contains text; false after timeout_s or when the child has exited.
    bool wait_log(const std::string& text, double timeout_s) {
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
        while (std::chrono::steady_clock::now() < end) {
            if (log().find(text) != std::string::npos) return true;
            if (!running() || wait(0) >= 0) return log().find(text) != std::string::npos;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return false;
    }
    long rss_kb() const {
        std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
        std::string line;
        while (std::getline(in, line))
            if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
        return -1;
    }

private:
    pid_t pid_ = -1;
    bool exited_ = false;
    int code_ = -1;
    std::string log_;
};

// Runs to completion; exit code, or -1 on timeout.
inline int run_child(const std::vector<std::string>& argv, const std::string& log,
                     double timeout_s) {
    Child c(argv, log);
    if (!c.started()) return -1;
    return c.wait(timeout_s);
}

}  // namespace pt_test
