// DDS Security (issue 19, docs/SECURITY.md): a walk-server with an identity made by walk-security,
// on loopback, and clients of every kind against it: a commander walks a route; an observer reads
// the state and can send nothing; an unauthenticated participant matches nothing and sees no state;
// certificates from another CA, expired or revoked, and a tampered permissions file are refused; a
// forged walking status (unauthenticated writer) is never delivered to a secured reader and a
// non-server identity cannot create a status writer.
//
// Every DDS participant of the test lives in a forked child (one security identity per process:
// Cyclone's security configuration is per domain, one domain per id and process); the test process
// itself never touches DDS. Each child reports a failure as text through a pipe.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/dds_security.hpp"
#include "walk/server/events.hpp"
#include "walk/server/server_process.hpp"
#include "walk/server/topics.hpp"
#include "walk_msgs.h"

namespace fs = std::filesystem;
using namespace walk::server;

namespace {

const std::string kWalkSecurity = std::string(WALK_SOURCE_DIR) + "/server/tools/walk-security";
const char* const kCommanderSubject = "CN=commander,OU=commander,O=humanoid-walk";

int run(const std::string& cmd) { return std::system(cmd.c_str()); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs fn in a forked child; "" from fn is a pass, anything else the failure. Bounded by timeout_s.
std::string inChild(const std::function<std::string()>& fn, double timeout_s) {
  int fds[2];
  if (pipe(fds) != 0) return "pipe failed";
  const pid_t pid = fork();
  if (pid < 0) return "fork failed";
  if (pid == 0) {
    close(fds[0]);
    std::string error;
    try {
      error = fn();
    } catch (const std::exception& e) {
      error = std::string("exception: ") + e.what();
    }
    if (!error.empty()) (void)!write(fds[1], error.data(), error.size());
    close(fds[1]);
    _exit(error.empty() ? 0 : 1);
  }
  close(fds[1]);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  bool done = false;
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      done = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!done) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  std::string text;
  char buf[512];
  ssize_t n;
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  while ((n = read(fds[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  if (!done) return "child did not finish within " + std::to_string(timeout_s) + " s " + text;
  if (!WIFEXITED(status)) return "child died (signal " + std::to_string(WTERMSIG(status)) + ") " + text;
  if (WEXITSTATUS(status) != 0 && text.empty()) return "child exited " + std::to_string(WEXITSTATUS(status));
  return text;
}

// One PKI and one secured lockstep server per test process.
class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("walk_security_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::string q = " >/dev/null";
    ok_ = run(kWalkSecurity + " init " + (root_ / "pki").string() + q) == 0 &&
          run(kWalkSecurity + " init " + (root_ / "other").string() + q) == 0 &&
          run(kWalkSecurity + " issue " + (root_ / "pki").string() +
              " commander expired --not-before 20200101000000Z --not-after 20200201000000Z" + q) == 0 &&
          run(kWalkSecurity + " issue " + (root_ / "pki").string() + " commander revoked" + q) == 0;
    if (!ok_) return;
    // Revoked: its own folder keeps the CRL from before the revocation (as a client that ignores
    // the revocation would), so the refusal seen is the server's.
    fs::copy_file(root_ / "pki/revoked/crl.pem", root_ / "crl_before.pem");
    ok_ = run(kWalkSecurity + " revoke " + (root_ / "pki").string() + " revoked" + q) == 0;
    fs::copy_file(root_ / "crl_before.pem", root_ / "pki/revoked/crl.pem", fs::copy_options::overwrite_existing);
    // Tampered: the observer's signed permissions with a publish rule for the requests added to the
    // signed text, not signed again.
    fs::copy(root_ / "pki/observer", root_ / "tampered");
    std::string p7s = slurp(root_ / "tampered/permissions.p7s");
    const std::string anchor = "<subscribe>";
    const auto at = p7s.find(anchor);
    ok_ = at != std::string::npos;
    p7s.insert(at, "<publish><topics><topic>rt/*/request/*</topic></topics></publish>");
    std::ofstream(root_ / "tampered/permissions.p7s") << p7s;

    robot_ = uniqueRobotName("sec");
    domain_ = testDomainId();
    server_ = new ServerProcess(defaultServerExecutable(""),
                                {"--robot", robot_, "--domain", std::to_string(domain_), "--clock", "lockstep",
                                 "--security", (root_ / "pki/server").string()},
                                (root_ / "server.log").string());
  }
  static void TearDownTestSuite() {
    delete server_;
    server_ = nullptr;
    fs::remove_all(root_);
  }
  void SetUp() override { ASSERT_TRUE(ok_) << "walk-security failed to make the test identities in " << root_; }

  static std::string identity(const std::string& name) {
    return (root_ / (name == "other" ? "other/commander" : name == "tampered" ? "tampered" : "pki/" + name)).string();
  }
  static ClientOptions clientOptions(const std::string& name) {
    ClientOptions c;
    c.robot = robot_;
    c.domain_id = domain_;
    if (!name.empty()) c.security_dir = identity(name);
    return c;
  }
  static std::string serverLog() { return slurp(root_ / "server.log"); }

  // A participant of `name` (empty: no security) cannot reach the server: either Cyclone refuses
  // it locally (construction throws) or it authenticates to nobody (no server within wait_s).
  static std::string mustNotReachServer(const std::string& name, double wait_s, bool expect_local_refusal) {
    try {
      Client c(clientOptions(name));
      if (expect_local_refusal) return "participant of '" + name + "' was created (expected a local refusal)";
      if (c.waitForServer(wait_s)) return "participant of '" + name + "' matched the server";
      return "";
    } catch (const std::exception& e) {
      if (!expect_local_refusal) return std::string("unexpected local refusal: ") + e.what();
      return "";
    }
  }

  static fs::path root_;
  static bool ok_;
  static std::string robot_;
  static std::uint32_t domain_;
  static ServerProcess* server_;
};

fs::path SecurityTest::root_;
bool SecurityTest::ok_ = false;
std::string SecurityTest::robot_;
std::uint32_t SecurityTest::domain_ = 0;
ServerProcess* SecurityTest::server_ = nullptr;

// Waits until a commander reaches the server (the secured server is up), so that each refusal
// below is a refusal and not a server still starting.
std::string commanderReachesServer(const ClientOptions& o) {
  Client c(o);
  if (!c.waitForServer(30.0)) return "the commander found no server within 30 s";
  return "";
}

TEST_F(SecurityTest, CommanderWalksARouteAndRepliesNameTheIdentityInControl) {
  const std::string error = inChild(
      [] {
        Client c(clientOptions("commander"));
        if (!c.waitForServer(30.0)) return std::string("no server within 30 s");
        RouteRequest route;
        route.waypoints.push_back({0.3, 0.0, 0.0});
        auto reply = c.request(route, 60.0);
        if (!reply) return std::string("no reply to the route");
        if (!reply->accepted) return "route refused: " + reply->reason;
        if (reply->control_holder != kCommanderSubject)
          return "reply names '" + reply->control_holder + "' in control, expected " + kCommanderSubject;
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(90);
        bool completed = false;
        while (!completed && std::chrono::steady_clock::now() < end) {
          for (const auto& w : c.takeWalkingStatus()) {
            if (w.status == walking_status::kCompleted) completed = true;
            if (w.status == walking_status::kFell || w.status == walking_status::kFailed)
              return "walk ended " + std::string(walking_status::name(w.status)) + ": " + w.detail;
          }
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        if (!completed) return std::string("walk not completed within 90 s");
        const auto s = c.latestState(5.0);
        if (!s) return std::string("no state after the walk");
        const double x = 0.5 * (s->X_WSole[0].p.x() + s->X_WSole[1].p.x());
        if (std::abs(x - 0.3) > 0.05) return "feet at x = " + std::to_string(x) + ", goal 0.3";
        return std::string();
      },
      150.0);
  EXPECT_EQ(error, "") << serverLog();
}

TEST_F(SecurityTest, UnauthenticatedParticipantMatchesNoRequestTopicAndSeesNoState) {
  ASSERT_EQ(inChild([] { return commanderReachesServer(clientOptions("commander")); }, 40.0), "") << serverLog();
  const std::string error = inChild(
      [] {
        ensureDomain(domain_);  // loopback, no security
        const dds_entity_t pp = dds_create_participant(domain_, nullptr, nullptr);
        if (pp < 0) return std::string("participant failed");
        const dds_entity_t t_route = dds_create_topic(pp, &walk_msg_dds__Route__desc,
                                                      topics::name(robot_, topics::kRouteRequest).c_str(), nullptr, nullptr);
        const dds_entity_t t_state = dds_create_topic(pp, &walk_msg_dds__RobotState__desc,
                                                      topics::name(robot_, topics::kState).c_str(), nullptr, nullptr);
        dds_qos_t* wq = topics::requestQos();
        const dds_entity_t w = dds_create_writer(pp, t_route, wq, nullptr);
        dds_delete_qos(wq);
        dds_qos_t* rq = topics::stateQos();
        const dds_entity_t r = dds_create_reader(pp, t_state, rq, nullptr);
        dds_delete_qos(rq);
        if (w < 0 || r < 0) return std::string("writer or reader failed");
        int states = 0;
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(4);
        while (std::chrono::steady_clock::now() < end) {
          void* samples[8] = {};
          dds_sample_info_t infos[8];
          const int n = dds_take(r, samples, infos, 8, 8);
          for (int i = 0; i < n; ++i) states += infos[i].valid_data;
          if (n > 0) dds_return_loan(r, samples, n);
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        dds_publication_matched_status_t pm{};
        dds_get_publication_matched_status(w, &pm);
        dds_subscription_matched_status_t sm{};
        dds_get_subscription_matched_status(r, &sm);
        if (pm.total_count != 0) return "the route writer matched " + std::to_string(pm.total_count) + " reader(s)";
        if (sm.total_count != 0) return "the state reader matched " + std::to_string(sm.total_count) + " writer(s)";
        if (states != 0) return std::to_string(states) + " state samples received";
        return std::string();
      },
      30.0);
  EXPECT_EQ(error, "");
}

TEST_F(SecurityTest, ObserverReadsStateButCannotSendRequests) {
  const std::string error = inChild(
      [] {
        Client c(clientOptions("observer"));
        if (c.canSend()) return std::string("the observer client has request writers");
        if (!c.waitForServer(30.0)) return std::string("the observer found no server (state writer) within 30 s");
        const auto s = c.latestState(10.0);
        if (!s) return std::string("the observer received no state");
        try {
          CommandRequest abort;
          abort.command = command::kAbort;
          Request request = abort;
          c.send(request);
          return std::string("send() did not refuse");
        } catch (const std::exception&) {
        }
        // A raw writer on a request topic with the observer's identity: access control refuses it,
        // so no request of this identity can ever be written, let alone delivered.
        const dds_entity_t pp = dds_create_participant(domain_, nullptr, nullptr);
        const dds_entity_t t = dds_create_topic(pp, &walk_msg_dds__Command__desc,
                                                topics::name(robot_, topics::kCommandRequest).c_str(), nullptr, nullptr);
        const dds_entity_t w = dds_create_writer(pp, t, nullptr, nullptr);
        if (w >= 0) return std::string("the observer identity created a writer on request/command");
        return std::string();
      },
      60.0);
  EXPECT_EQ(error, "") << serverLog();
}

TEST_F(SecurityTest, CertificateFromAnotherCaIsRefused) {
  ASSERT_EQ(inChild([] { return commanderReachesServer(clientOptions("commander")); }, 40.0), "") << serverLog();
  // Valid in its own CA, so its participant is created; the server's handshake refuses it.
  EXPECT_EQ(inChild([] { return mustNotReachServer("other", 6.0, false); }, 30.0), "");
}

TEST_F(SecurityTest, ExpiredCertificateIsRefused) {
  EXPECT_EQ(inChild([] { return mustNotReachServer("expired", 6.0, true); }, 30.0), "");
}

TEST_F(SecurityTest, TamperedPermissionsAreRefused) {
  EXPECT_EQ(inChild([] { return mustNotReachServer("tampered", 6.0, true); }, 30.0), "");
}

TEST_F(SecurityTest, RevokedCertificateIsRefusedByTheServer) {
  ASSERT_EQ(inChild([] { return commanderReachesServer(clientOptions("commander")); }, 40.0), "") << serverLog();
  // Its own folder holds the CRL from before the revocation: only the server's CRL refuses it.
  EXPECT_EQ(inChild([] { return mustNotReachServer("revoked", 6.0, false); }, 30.0), "");
}

TEST_F(SecurityTest, ForgedStatusIsNotDelivered) {
  ASSERT_EQ(inChild([] { return commanderReachesServer(clientOptions("commander")); }, 40.0), "") << serverLog();
  // The forger: an unauthenticated participant writing "completed" statuses for 8 s.
  const pid_t forger = fork();
  ASSERT_GE(forger, 0);
  if (forger == 0) {
    ensureDomain(domain_);
    const dds_entity_t pp = dds_create_participant(domain_, nullptr, nullptr);
    const dds_entity_t t = dds_create_topic(pp, &walk_msg_dds__WalkingStatus__desc,
                                            topics::name(robot_, topics::kWalkingStatus).c_str(), nullptr, nullptr);
    dds_qos_t* q = topics::statusQos();
    const dds_entity_t w = dds_create_writer(pp, t, q, nullptr);
    dds_delete_qos(q);
    walk_msg_dds__WalkingStatus_ m{};
    m.status = walking_status::kCompleted;
    m.detail = const_cast<char*>("forged");
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(8);
    while (std::chrono::steady_clock::now() < end) {
      dds_write(w, &m);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    _exit(0);
  }
  const std::string error = inChild(
      [] {
        Client c(clientOptions("commander"));
        if (!c.waitForServer(30.0)) return std::string("no server");
        // A raw reader of walking status with the commander's identity (no client-side filter).
        const dds_entity_t pp = dds_create_participant(domain_, nullptr, nullptr);
        const dds_entity_t t = dds_create_topic(pp, &walk_msg_dds__WalkingStatus__desc,
                                                topics::name(robot_, topics::kWalkingStatus).c_str(), nullptr, nullptr);
        dds_qos_t* q = topics::statusQos();
        const dds_entity_t r = dds_create_reader(pp, t, q, nullptr);
        // A non-server identity cannot create a status writer either.
        const dds_entity_t w = dds_create_writer(pp, t, q, nullptr);
        dds_delete_qos(q);
        if (r < 0) return std::string("status reader failed");
        if (w >= 0) return std::string("the commander identity created a writer on status/walking");
        // Genuine statuses: a short walk of the server, 10 cm ahead of where the robot stands.
        const auto s = c.latestState(10.0);
        if (!s) return std::string("no state");
        RouteRequest route;
        route.waypoints.push_back({0.5 * (s->X_WSole[0].p.x() + s->X_WSole[1].p.x()) + 0.1,
                                   0.5 * (s->X_WSole[0].p.y() + s->X_WSole[1].p.y()), 0.0});
        auto reply = c.request(route, 60.0);
        if (!reply || !reply->accepted) return "route refused or unanswered: " + (reply ? reply->reason : std::string());
        int forged = 0, genuine = 0;
        const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (std::chrono::steady_clock::now() < end) {
          void* samples[16] = {};
          dds_sample_info_t infos[16];
          const int n = dds_take(r, samples, infos, 16, 16);
          for (int i = 0; i < n; ++i) {
            if (!infos[i].valid_data) continue;
            const auto* s = static_cast<const walk_msg_dds__WalkingStatus_*>(samples[i]);
            if (s->detail && std::string(s->detail) == "forged") ++forged;
            else ++genuine;
          }
          if (n > 0) dds_return_loan(r, samples, n);
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        if (forged != 0) return std::to_string(forged) + " forged statuses delivered";
        if (genuine == 0) return std::string("no genuine status either (the reader saw nothing)");
        return std::string();
      },
      60.0);
  int status = 0;
  waitpid(forger, &status, 0);
  EXPECT_EQ(error, "") << serverLog();
}

}  // namespace
