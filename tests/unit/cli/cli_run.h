// Runs the `lucent` binary as a user would: every CLI test file includes this.
#pragma once

#include <signal.h>
#include <support/test_support.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace lucent::cli_test {

struct RunResult {
    int exitCode = -1;
    std::string out;
    std::string err;
};

inline std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\'') {
            q += "'\\''";
        } else {
            q += c;
        }
    }
    return q + "'";
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline RunResult runLucent(const std::string& args) {
    static test::TempDir scratch;
    const auto errPath = scratch / "stderr.txt";
    const std::string cmd = quote(LUCENT_CLI_PATH) + " " + args + " 2>" + quote(errPath.string());
    RunResult r;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe)
        return r;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(pipe);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.err = slurp(errPath);
    return r;
}

inline int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n + (!s.empty() && s.back() != '\n');
}

struct BoundedRun {
    int exitCode = -1;  // 128 + signal when killed
    std::string out, err;
    double seconds = 0;
    double peakRssMb = 0;
    bool timedOut = false;
};

// Runs `lucent ARGS` through sh, killed after timeoutSeconds; wait4 gives the peak RSS.
inline BoundedRun runBounded(const std::string& args, int timeoutSeconds = 20) {
    static test::TempDir scratch;
    const auto outPath = scratch / "stdout.txt", errPath = scratch / "stderr.txt";
    const std::string cmd = "exec " + quote(LUCENT_CLI_PATH) + " " + args + " >" +
                            quote(outPath.string()) + " 2>" + quote(errPath.string()) +
                            " </dev/null";
    BoundedRun r;
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        ::setpgid(0, 0);
        ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    rusage usage{};
    while (true) {
        const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
        if (done == pid)
            break;
        if (std::chrono::steady_clock::now() - start > std::chrono::seconds(timeoutSeconds)) {
            r.timedOut = true;
            ::kill(-pid, SIGKILL);
            ::wait4(pid, &status, 0, &usage);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.peakRssMb = double(usage.ru_maxrss) / 1024.0;
    r.out = slurp(outPath);
    r.err = slurp(errPath);
    return r;
}

// runBounded with each argument quoted (paths with spaces or quotes are passed as they are).
inline BoundedRun runMeasured(const std::vector<std::string>& args, int timeoutSeconds = 300) {
    std::string line;
    for (const auto& a : args) line += quote(a) + " ";
    return runBounded(line, timeoutSeconds);
}

}  // namespace lucent::cli_test
