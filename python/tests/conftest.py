"""A lockstep walk-server of the small robot for the tests (DDS on loopback).

The server is $WALK_SERVER (bash setup.sh test sets it to the built one), else walk-server on
PATH; the module humanoid_walk is found on PYTHONPATH (setup.sh: <build>/python). The robot
namespace and DDS domain belong to this process (py_<pid>, 1 + pid % 200, like the C++ tests).
"""
import os
import shutil
import subprocess
import tempfile
import time

import pytest

import humanoid_walk as hw


class Server:
    def __init__(self, executable):
        self.robot = f"py_{os.getpid()}"
        self.domain_id = 1 + os.getpid() % 200
        self.log = tempfile.NamedTemporaryFile(mode="w+", prefix="walk-server-", suffix=".log", delete=False)
        self.process = subprocess.Popen(
            [executable, "--clock", "lockstep", "--model", "small", "--robot", self.robot,
             "--domain", str(self.domain_id)],
            stdout=self.log, stderr=subprocess.STDOUT)

    def output(self):
        with open(self.log.name) as f:
            return f.read()

    def wait_started(self, timeout_s):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if "walk-server: robot" in self.output():
                return
            if self.process.poll() is not None:
                pytest.fail(f"walk-server exited with {self.process.returncode}:\n{self.output()}")
            time.sleep(0.05)
        pytest.fail(f"walk-server did not start within {timeout_s} s:\n{self.output()}")

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.unlink(self.log.name)


@pytest.fixture(scope="session")
def server():
    executable = os.environ.get("WALK_SERVER") or shutil.which("walk-server")
    if not executable or not os.access(executable, os.X_OK):
        pytest.fail("no walk-server: set WALK_SERVER=<build>/server/walk-server or put walk-server on PATH")
    s = Server(executable)
    s.wait_started(60.0)
    yield s
    s.stop()


@pytest.fixture(scope="session")
def robot(server):
    """One client for the whole session (it keeps control of the robot between tests)."""
    return hw.Client(robot=server.robot, domain_id=server.domain_id, connect_timeout_s=30.0, reply_timeout_s=60.0)
