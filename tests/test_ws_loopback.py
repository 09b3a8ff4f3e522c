"""The workspace's graph listens on loopback only unless the user sets an address.

The env hook of bi_bringup (launch/env-hooks/50.bi_loopback.sh, sourced by devel/setup.bash and
so by bin/ws-env) sets ROS_IP=127.0.0.1 when neither ROS_IP nor ROS_HOSTNAME is set. Checked on a
live roscore and a rospy node with a publisher and a service, from the kernel's table of
listening sockets (/proc/net/tcp*), not from what ROS says about itself.
"""
import os
import pathlib
import signal
import socket
import subprocess
import time
import xmlrpc.client

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
WS_ENV = str(ROOT / "bin" / "ws-env")
PROBE = """
import rospy
from std_msgs.msg import String
from std_srvs.srv import Trigger, TriggerResponse
rospy.init_node("loopback_probe")
pub = rospy.Publisher("probe", String, queue_size=1)
rospy.Service("probe_srv", Trigger, lambda req: TriggerResponse(True, ""))
rospy.spin()
"""


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("ROS_IP", "ROS_HOSTNAME")}
    env.update(extra)
    return env


def ws_env_var(env, name):
    out = subprocess.run([WS_ENV, "printenv", name], env=env, capture_output=True, text=True)
    return out.stdout.strip() if out.returncode == 0 else None


def test_loopback_is_the_default_and_a_users_address_is_kept():
    assert ws_env_var(clean_env(), "ROS_IP") == "127.0.0.1"
    assert ws_env_var(clean_env(ROS_IP="10.11.12.13"), "ROS_IP") == "10.11.12.13"
    # a user who names the machine by ROS_HOSTNAME gets no ROS_IP beside it
    env = clean_env(ROS_HOSTNAME="robot.local")
    assert ws_env_var(env, "ROS_IP") is None
    assert ws_env_var(env, "ROS_HOSTNAME") == "robot.local"


def listening_inodes():
    """{socket inode: (address, port)} of every listening TCP socket on the machine."""
    out = {}
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = pathlib.Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            if f[3] != "0A":          # LISTEN
                continue
            hexaddr, hexport = f[1].split(":")
            if len(hexaddr) == 8:
                addr = socket.inet_ntoa(bytes.fromhex(hexaddr)[::-1])
            else:
                raw = bytes.fromhex(hexaddr)
                addr = socket.inet_ntop(socket.AF_INET6, b"".join(raw[i:i + 4][::-1] for i in range(0, 16, 4)))
            out[f[9]] = (addr, int(hexport, 16))
    return out


def descendants(root):
    """root and every process below it (from /proc/*/stat)."""
    parent = {}
    for d in pathlib.Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
                parent[int(d.name)] = int(stat.rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                pass
    found, grew = {root}, True
    while grew:
        new = {p for p, pp in parent.items() if pp in found} - found
        found |= new
        grew = bool(new)
    return found


def sockets_of(pid, table):
    """(process name, address, port) of the listening sockets process `pid` holds."""
    out = []
    try:
        name = pathlib.Path(f"/proc/{pid}/comm").read_text().strip()
        fds = list(pathlib.Path(f"/proc/{pid}/fd").iterdir())
    except OSError:
        return out
    for fd in fds:
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith("socket:["):
            inode = target[8:-1]
            if inode in table:
                out.append((name, *table[inode]))
    return out


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(cond, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if cond():
                return
        except (OSError, xmlrpc.client.Error):
            pass
        time.sleep(0.2)
    pytest.fail(f"timed out after {timeout} s waiting for {what}")


@pytest.fixture()
def graph():
    port = free_port()
    env = clean_env(ROS_MASTER_URI=f"http://localhost:{port}")
    procs = [subprocess.Popen([WS_ENV, "roscore", "-p", str(port)], env=env, start_new_session=True,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    master = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
    try:
        wait_for(lambda: master.getSystemState("/t")[0] == 1, 30, "the roscore")
        procs.append(subprocess.Popen([WS_ENV, "python", "-c", PROBE], env=env, start_new_session=True,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        wait_for(lambda: master.lookupService("/t", "/probe_srv")[0] == 1, 30, "the probe's service")
        yield master, procs
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGINT)
                p.wait(10)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                os.killpg(p.pid, signal.SIGKILL)


def test_master_and_rospy_nodes_listen_on_loopback_only(graph):
    master, procs = graph
    table = listening_inodes()
    held = [s for p in procs for pid in descendants(p.pid) for s in sockets_of(pid, table)]
    names = {s[0] for s in held}
    assert "rosmaster" in names and "python" in names, held
    # rosout is roscpp: its XML-RPC port follows ROS_IP, its TCPROS port does not (README)
    python_side = [s for s in held if s[0] != "rosout"]
    assert len(python_side) >= 3, held      # the master; the probe's XML-RPC and TCPROS
    for name, addr, port in python_side:
        assert addr.startswith("127.") or addr == "::1", f"{name} listens on {addr}:{port}"
    # and what the master hands out to other nodes is a loopback address
    for node in ("/loopback_probe", "/rosout"):
        code, _, uri = master.lookupNode("/t", node)
        assert code == 1 and uri.startswith("http://127.0.0.1:"), (node, uri)
    code, _, srv = master.lookupService("/t", "/probe_srv")
    assert srv.startswith("rosrpc://127.0.0.1:"), srv
