"""DDS Security from Python (docs/SECURITY.md): a commander identity walks a route on a secured
walk-server and the replies name it in control. Its own server and domain (1 + (pid + 99) % 200):
one process has one security configuration per domain."""
import os
import shutil
import subprocess
import tempfile

import pytest

import humanoid_walk as hw


HERE = os.path.dirname(os.path.abspath(__file__))
WALK_SECURITY = os.path.join(HERE, "..", "..", "server", "tools", "walk-security")


@pytest.fixture(scope="module")
def secured():
    executable = os.environ.get("WALK_SERVER") or shutil.which("walk-server")
    if not executable or not shutil.which("openssl"):
        pytest.fail("no walk-server or no openssl")
    pki = tempfile.mkdtemp(prefix="walk-py-pki-")
    subprocess.run([WALK_SECURITY, "init", os.path.join(pki, "p")], check=True, stdout=subprocess.DEVNULL)
    log = tempfile.NamedTemporaryFile(mode="w+", prefix="walk-server-sec-", suffix=".log", delete=False)
    robot, domain = f"pysec_{os.getpid()}", 1 + (os.getpid() + 99) % 200
    process = subprocess.Popen(
        [executable, "--clock", "lockstep", "--model", "small", "--robot", robot, "--domain", str(domain),
         "--security", os.path.join(pki, "p", "server")], stdout=log, stderr=subprocess.STDOUT)
    yield robot, domain, os.path.join(pki, "p")
    process.terminate()
    process.wait(timeout=10)
    shutil.rmtree(pki)
    os.unlink(log.name)


def test_commander_walks_and_is_named_in_control(secured):
    robot_name, domain, pki = secured
    robot = hw.Client(robot=robot_name, domain_id=domain, security_dir=os.path.join(pki, "commander"),
                      connect_timeout_s=30.0, reply_timeout_s=60.0)
    start = robot.state().p_WSole.mean(axis=0)
    robot.route([(start[0] + 0.2, start[1], 0.0)])
    assert robot.control_holder == "CN=commander,OU=commander,O=humanoid-walk"
    result = robot.wait_for_walk(timeout_s=120)
    assert result.end == hw.WalkEnd.completed, result
    end = robot.state().p_WSole.mean(axis=0)
    assert abs(end[0] - (start[0] + 0.2)) < 0.05
