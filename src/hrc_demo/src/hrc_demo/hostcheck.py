"""Before a host joins a ROS graph on another computer: is ROS_IP one of this host's addresses,
and does the master at ROS_MASTER_URI answer? (`bin/ros-host-check`, run by the two-host demo
on each host before its nodes.) Without these checks a wrong ROS_IP shows up as subscribers
that never receive (the other host cannot connect to the advertised address) and a wrong
master URI as nodes that wait forever.

`host_addresses()` reads `ip -j addr`; `check_ros_ip` and `check_master` return "" when fine,
else the error to print (naming the variable, the value and what was found)."""
import json
import socket
import subprocess
import time
import urllib.parse
import xmlrpc.client


def host_addresses():
    """This host's (this network namespace's) IPv4 and IPv6 addresses."""
    out = subprocess.run(["ip", "-j", "addr"], capture_output=True, text=True, check=True).stdout
    return sorted({a["local"] for link in json.loads(out) for a in link.get("addr_info", [])})


def check_ros_ip(ros_ip, addresses):
    if not ros_ip:
        return ""                       # ROS_HOSTNAME or the hostname is used instead
    if ros_ip not in addresses:
        return (f"ROS_IP={ros_ip} is not one of this host's addresses ({', '.join(addresses)}): "
                "the other host could not connect to this host's nodes")
    return ""


def check_loopback(ros_ip, master_uri):
    """"" unless this host's nodes would listen on loopback only (ROS_IP 127.x, the workspace's
    default from launch/env-hooks/50.bi_loopback.sh) while the master is on another host."""
    host = urllib.parse.urlparse(master_uri or "").hostname or ""
    if ros_ip.startswith("127.") and host and host != "localhost" and not host.startswith("127."):
        return (f"ROS_IP={ros_ip} (loopback, the workspace's default when ROS_IP is not set) but "
                f"ROS_MASTER_URI={master_uri} is another host: export ROS_IP=<this host's address "
                "on the robot network>")
    return ""


def check_master(uri, wait=10.0, caller="/ros_host_check"):
    """"" when the master at `uri` answers within `wait` s, else the error naming the URI."""
    parsed = urllib.parse.urlparse(uri or "")
    if parsed.scheme != "http" or not parsed.hostname:
        return f"ROS_MASTER_URI={uri!r} is not an http://HOST:PORT address"
    deadline = time.monotonic() + wait
    reason = ""
    while True:
        old = socket.getdefaulttimeout()
        socket.setdefaulttimeout(min(2.0, max(0.2, wait)))
        try:
            code, _msg, _pid = xmlrpc.client.ServerProxy(uri).getPid(caller)
            if code == 1:
                return ""
            reason = f"answered code {code}"
        except (OSError, xmlrpc.client.Error) as exc:
            reason = f"{type(exc).__name__}: {exc}"
        finally:
            socket.setdefaulttimeout(old)
        if time.monotonic() >= deadline:
            return f"cannot reach the ROS master at ROS_MASTER_URI={uri} within {wait:g} s ({reason})"
        time.sleep(0.2)


def main(argv=None):
    import argparse
    import os
    import sys
    ap = argparse.ArgumentParser(description="check ROS_IP and ROS_MASTER_URI of this host")
    ap.add_argument("--wait", type=float, default=10.0, help="s to wait for the master")
    ap.add_argument("--no-master", action="store_true", help="check ROS_IP only")
    a = ap.parse_args(argv)
    errors = [check_ros_ip(os.environ.get("ROS_IP", ""), host_addresses()),
              check_loopback(os.environ.get("ROS_IP", ""), os.environ.get("ROS_MASTER_URI", ""))]
    if not a.no_master:
        errors.append(check_master(os.environ.get("ROS_MASTER_URI", ""), a.wait))
    errors = [e for e in errors if e]
    for e in errors:
        print(f"ros-host-check: {e}", file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    raise SystemExit(main())
