"""hrc_demo.hostcheck: ROS_IP among the host's addresses, the master reachable (errors named)."""
import socket

from hrc_demo.hostcheck import check_master, check_ros_ip, host_addresses


def test_host_addresses_include_loopback():
    assert "127.0.0.1" in host_addresses()


def test_ros_ip_not_on_this_host_is_named():
    err = check_ros_ip("10.123.45.67", ["127.0.0.1", "192.0.2.2"])
    assert "ROS_IP=10.123.45.67" in err and "192.0.2.2" in err
    assert check_ros_ip("127.0.0.1", ["127.0.0.1"]) == ""
    assert check_ros_ip("", ["127.0.0.1"]) == ""


def test_unreachable_master_names_the_uri():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()                                   # nothing listens there now
    uri = f"http://127.0.0.1:{port}"
    err = check_master(uri, wait=0.3)
    assert f"ROS_MASTER_URI={uri}" in err and "cannot reach" in err
    assert "not an http" in check_master("localhost:11311", wait=0.1)


def test_loopback_ros_ip_with_a_remote_master_is_named():
    from hrc_demo.hostcheck import check_loopback
    err = check_loopback("127.0.0.1", "http://10.0.0.2:11311")
    assert "ROS_IP=127.0.0.1" in err and "http://10.0.0.2:11311" in err
    assert check_loopback("127.0.0.1", "http://localhost:11311") == ""
    assert check_loopback("127.0.0.1", "http://127.0.0.1:40000") == ""
    assert check_loopback("10.0.0.1", "http://10.0.0.2:11311") == ""
